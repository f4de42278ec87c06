# UR5 with its tool pointing down on a large ball (a curved part, R = 0.4 m), Hunt-Crossley
# contact with friction: press 10 N along the *local* normal while the tool wipes a 5 cm
# circle. The controller's K-hat = k-hat n-hat^T is rebuilt at every step from its estimate
# of the ball at the current contact point, so the force direction turns with the surface.
name: ur5_ball_circle
description: AFSMC on a UR5, 5 cm circle on a ball at 10 N, Hunt-Crossley contact with friction
seed: 0
robot:
  example_robot_data: ur5
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, -1.571, 1.571, -1.571, -1.571, 0.0]
  task_position: [0.45, 0.109, 0.40, 0.0, 0.0, 0.0]
environment:
  # The top of the ball is the start point; the robot's base (the origin) stays outside it.
  surface: {type: sphere, center: [0.45, 0.109, 0.0], radius: 0.4}
  contact:
    type: hunt_crossley
    stiffness: 2.0e5    # F = k delta^1.5 [N/m^1.5]: 10 N at 1.36 mm depth
    damping: 1.0e6      # lambda [N s/m^2.5]: 50 N s/m at 10 N
    exponent: 1.5
    friction: {coulomb: 0.2, viscous: 1.0, regularization_velocity: 1.0e-3}
estimates:
  # Hunt-Crossley has no linear k: the local slope 1.5 k delta^0.5 at 10 N.
  stiffness: 1.1e4
controller:
  type: afsmc
  period: 1.0e-3
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: circle
    direction: [1.0, 0.0, 0.0]
    radius: 0.025
    period: 3.0
    ramp_time: 1.0
    start_time: 1.0
simulation:
  duration: 8.0
  step: 5.0e-4
  torque_limits: urdf
