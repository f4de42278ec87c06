# kinova from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: kinova_press
description: kinova (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: kinova
  frame: j2s6s200_end_effector
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-1.591241, 1.294045, 1.352872, -0.366868, 1.592423, -0.165589]
environment:
  surface:
    type: plane
    point: [-0.656856, -0.098248, 0.465111]
    normal: [-0.1004, 0.1595, 0.9821]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.9254, -0.3776, -0.0333]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
