# talos_arm from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: talos_arm_press
description: talos_arm (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no
  gains given
robot:
  example_robot_data: talos_arm
  locked_joints: {gripper_left_joint: 0.0}
  frame: gripper_left_base_link
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [1.450954, 1.433286, -1.832605, -1.399709, -0.094325, -0.201291]
environment:
  surface:
    type: plane
    point: [0.074959, 0.384051, 0.382232]
    normal: [0.3419, -0.0863, 0.9358]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
# The URDF declares joint friction (<dynamics friction damping>): the plant has it, the
# controller's model reads it, and the controller compensates it (docs: "Joint friction").
controller: {type: afsmc, period: 0.001, friction_compensation: true}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.9203, -0.1708, -0.352]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
