# UR5 (example-robot-data, n = 6) with its tool pointing into a wall in front of it: press
# 15 N along the wall normal while the tool traces a raster (3 strokes of 8 cm, 3 cm apart)
# on the wall, holding the tool orientation (full 6D task, m = n: no redundancy).
name: ur5_wall
description: AFSMC on a UR5, raster on a vertical wall at 15 N, orientation held
seed: 0
robot:
  example_robot_data: ur5
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  # Tool z axis along world +x; IK moves the tool onto the wall at x = 0.5 m.
  q: [0.0, -1.571, 1.571, 0.0, 1.571, 0.0]
  task_position: [0.5, 0.109, 0.42, 0.0, 0.0, 0.0]
environment:
  surface: {type: plane, point: [0.5, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: kelvin_voigt, stiffness: 1.0e4, damping: 20.0}
controller:
  type: afsmc
  period: 1.0e-3
references:
  force: {type: minimum_jerk, final: 15.0, duration: 0.5}
  position:
    type: raster
    direction: [0.0, 1.0, 0.0]
    length: 0.08
    spacing: 0.03
    lines: 3
    scan_duration: 2.0
    step_duration: 1.0
    start_time: 1.0
simulation:
  duration: 10.0
  step: 5.0e-4
  torque_limits: urdf
