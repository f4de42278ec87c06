# A short UR5 run for the viewer tests: the tool presses on a ball (radius 0.3 m) and moves
# 6 cm over it with its axis on the normal (orientation: normal), so the tool frame, the
# desired and measured force and the desired path on the ball are all in view.
name: viz_ur5_ball
robot:
  example_robot_data: ur5
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, -1.571, 1.571, -1.571, -1.571, 0.0]
  task_position: [0.45, 0.109, 0.40, 0.0, 0.0, 0.0]
environment:
  surface: {type: sphere, center: [0.45, 0.109, 0.10], radius: 0.3}
  contact: {type: kelvin_voigt, stiffness: 1.0e4, damping: 20.0}
controller:
  type: afsmc
  period: 1.0e-3
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.2}
  position:
    type: line
    direction: [1.0, 0.0, 0.0]
    length: 0.06
    duration: 0.6
    start_time: 0.2
    orientation: normal
simulation:
  duration: 0.8
  step: 1.0e-3
