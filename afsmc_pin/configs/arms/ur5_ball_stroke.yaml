# UR5 drawing a 24 cm stroke over a ball of radius 0.3 m at 10 N, the tool kept along the
# surface normal: the stroke is the geodesic of 24 cm of arc from the top (it ends 46°
# down the side), and the tool turns with the surface. No gains given: derived from the
# controller's model. The task window covers the whole stroke (from t = 1 s).
name: ur5_ball_stroke
description: AFSMC on a UR5, 24 cm stroke over a 0.3 m ball at 10 N, tool along the normal
seed: 0
robot:
  example_robot_data: ur5
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, -1.571, 1.571, -1.571, -1.571, 0.0]
  task_position: [0.45, 0.109, 0.40, 0.0, 0.0, 0.0]   # the top of the ball, tool down
environment:
  surface: {type: sphere, center: [0.45, 0.109, 0.10], radius: 0.3}
  contact:
    type: kelvin_voigt
    stiffness: 1.0e4
    damping: 20.0
    friction: {coulomb: 0.2, viscous: 1.0, regularization_velocity: 1.0e-3}
controller:
  type: afsmc
  period: 1.0e-3
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [1.0, 0.0, 0.0]
    length: 0.24
    duration: 6.0
    start_time: 1.0
    orientation: normal
simulation:
  duration: 8.0
  step: 5.0e-4
  torque_limits: urdf
task:
  window: 7.0
