# bravo7_no_ee from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (README, "Gains from the model").
name: bravo7_no_ee_press
description: bravo7_no_ee (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: bravo7_no_ee
  frame: contact_point
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-1.495808, 2.5056, 1.789493, 0.711221, 1.577568, 1.547547]
environment:
  surface:
    type: plane
    point: [-0.215412, -0.273742, 0.060684]
    normal: [0.6284, -0.3489, 0.6953]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.0456, 0.9088, 0.4148]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
