# ur5_gripper from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur5_gripper_press
description: ur5_gripper (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: ur5_gripper
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.790468, 0.571035, -1.792556, -0.141762, -1.61852, 0.679116]
environment:
  surface:
    type: plane
    point: [0.324443, 0.477312, 0.127971]
    normal: [0.1109, 0.1798, 0.9774]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.1254, -0.9782, 0.1657]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
