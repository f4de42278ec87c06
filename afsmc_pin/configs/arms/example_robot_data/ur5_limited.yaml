# ur5_limited from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur5_limited_press
description: ur5_limited (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: ur5_limited
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-1.298161, 0.145655, -1.793776, 0.245553, -1.457407, -0.677686]
environment:
  surface:
    type: plane
    point: [0.240602, -0.420551, 0.321989]
    normal: [-0.0642, -0.1907, 0.9796]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.583, -0.7895, -0.1919]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
