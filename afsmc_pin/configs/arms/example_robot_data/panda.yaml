# panda from example-robot-data, n = 7: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: panda_press
description: panda (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-0.364455, -1.056517, 0.143716, -2.281709, -0.003407, 1.200774, -0.728546]
environment:
  surface:
    type: plane
    point: [0.18259, -0.027103, 0.552951]
    normal: [0.0646, 0.114, 0.9914]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.3417, 0.9309, -0.1293]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
