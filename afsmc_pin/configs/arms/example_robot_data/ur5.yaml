# ur5 from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur5_press
description: ur5 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: ur5
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.433076, 0.24609, -1.875124, 0.376027, -1.874906, 0.647958]
environment:
  surface:
    type: plane
    point: [0.377279, 0.267503, 0.272951]
    normal: [0.1449, 0.3969, 0.9063]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.1334, -0.8998, 0.4154]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
