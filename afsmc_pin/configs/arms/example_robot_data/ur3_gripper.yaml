# ur3_gripper from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur3_gripper_press
description: ur3_gripper (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: ur3_gripper
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [1.061609, -1.70534, -1.884767, -0.818016, 1.526798, -0.530198]
environment:
  surface:
    type: plane
    point: [-0.262581, -0.232417, 0.247908]
    normal: [0.1843, 0.2399, 0.9531]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.9822, 0.0088, 0.1877]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
