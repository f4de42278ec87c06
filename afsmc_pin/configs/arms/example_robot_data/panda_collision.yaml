# panda_collision from example-robot-data, n = 7: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: panda_collision_press
description: panda_collision (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: panda_collision
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-0.392085, -1.046338, 0.206045, -2.228751, 0.390476, 1.169307, 0.827776]
environment:
  surface:
    type: plane
    point: [0.202961, 0.075979, 0.567684]
    normal: [-0.0048, -0.1854, 0.9826]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.9831, -0.1806, -0.0293]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
