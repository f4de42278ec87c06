# Franka Panda (example-robot-data, n = 7, fingers locked) wiping a 5 cm circle on a table at
# 10 N, tool pointing down, orientation held (6D task, m = 6 < n = 7): the elbow's
# self-motion is held at the initial posture by the null-space term J- s_q of eq. (16).
name: panda_table_circle
description: AFSMC on a Panda, 5 cm circle on a table at 10 N, posture held in the null space
seed: 0
robot:
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
initial:
  # The "ready" posture; IK puts the tool tip on the table at (0.45, 0, 0.40) m.
  q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  task_position: [0.45, 0.0, 0.40, 0.0, 0.0, 0.0]
environment:
  surface: {type: plane, point: [0.0, 0.0, 0.40], normal: [0.0, 0.0, 1.0]}
  contact:
    type: kelvin_voigt
    stiffness: 1.0e4
    damping: 20.0
    friction: {coulomb: 0.2, viscous: 1.0, regularization_velocity: 1.0e-3}
controller:
  type: afsmc
  # No gains: derived from the controller's model at q0 (docs: "Gains from the model").
  period: 5.0e-4
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: circle
    direction: [1.0, 0.0, 0.0]
    radius: 0.025
    period: 2.0
    ramp_time: 1.0
    start_time: 1.0
simulation:
  duration: 8.0
  step: 5.0e-4
  torque_limits: urdf
