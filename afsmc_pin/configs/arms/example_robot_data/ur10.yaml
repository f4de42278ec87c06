# ur10 from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur10_press
description: ur10 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: ur10
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.296199, -0.009151, -1.693804, 0.264849, -1.626286, 1.032951]
environment:
  surface:
    type: plane
    point: [0.564863, 0.338436, 0.593555]
    normal: [0.1102, 0.0916, 0.9897]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.6613, -0.7366, 0.1418]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
