# xarm7 from example-robot-data, n = 7: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: xarm7_press
description: xarm7 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: xarm7
  frame: link_eef
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [1.803576, -0.804233, -0.198489, 0.688902, 0.082017, 1.011313, -1.20212]
environment:
  surface:
    type: plane
    point: [0.003259, 0.289166, 0.503301]
    normal: [0.2367, -0.4345, 0.869]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
# The URDF declares joint friction (<dynamics friction damping>): the plant has it, the
# controller's model reads it, and the controller compensates it (docs: "Joint friction").
controller: {type: afsmc, period: 0.001, friction_compensation: true}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.8977, 0.2443, 0.3667]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
