# xarm7 from example-robot-data, n = 7: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (README, "Gains from the model").
name: xarm7_press
description: xarm7 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: xarm7
  frame: link_eef
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.644043, 0.044134, -0.114073, 0.761906, -0.641414, 0.767571, 1.880985]
environment:
  surface:
    type: plane
    point: [0.367981, 0.206726, 0.251436]
    normal: [-0.2593, 0.3349, 0.9059]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.5867, -0.6904, 0.4232]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
