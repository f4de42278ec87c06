# Franka Panda wiping a 5 cm circle on a rod (a cylinder of radius 0.1 m across the arm) at
# 10 N, the tool kept along the surface normal: the circle is rolled onto the rod (a circle
# on the unrolled cylinder) and the tool turns with the normal, ±17° over each revolution.
# No gains given: derived from the controller's model. The task window covers the path.
name: panda_cylinder_circle
description: AFSMC on a Panda, 5 cm circle on a 0.1 m rod at 10 N, tool along the normal
seed: 0
robot:
  example_robot_data: panda
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  task_position: [0.45, 0.0, 0.40, 0.0, 0.0, 0.0]   # the top of the rod, tool down
environment:
  surface: {type: cylinder, point: [0.45, 0.0, 0.30], axis: [0.0, 1.0, 0.0], radius: 0.1}
  contact:
    type: kelvin_voigt
    stiffness: 1.0e4
    damping: 20.0
    friction: {coulomb: 0.2, viscous: 1.0, regularization_velocity: 1.0e-3}
controller:
  type: afsmc
  period: 5.0e-4
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: circle
    direction: [1.0, 0.0, 0.0]
    radius: 0.025
    period: 3.0
    ramp_time: 1.0
    start_time: 1.0
    orientation: normal
simulation:
  duration: 8.0
  step: 5.0e-4
  torque_limits: urdf
task:
  window: 7.0
