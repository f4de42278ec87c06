# ur3_limited from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur3_limited_press
description: ur3_limited (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: ur3_limited
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-1.466917, -1.754423, 1.831486, -1.607474, -1.529536, 1.224182]
environment:
  surface:
    type: plane
    point: [0.141042, -0.236751, 0.289727]
    normal: [-0.0368, -0.0444, 0.9983]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.4351, 0.9001, 0.024]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
