# panda from example-robot-data, n = 7: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (README, "Gains from the model").
name: panda_press
description: panda (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-1.724682, 0.355386, -0.049849, -2.376002, 0.151742, 2.491653, -1.290374]
environment:
  surface:
    type: plane
    point: [-0.086347, -0.444007, 0.056268]
    normal: [-0.1191, -0.2112, 0.9702]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.9762, 0.1532, 0.1532]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
