# KUKA KR210 L150 (rtb-data, unedited URDF: effort="0", so torque_limits none): presses 50 N on a table 0.1 mm below
# the tool (tool down, sigma_min(J) 0.56), then draws a 5 cm line. No gains given. A new user's config.
name: kr210_press
description: KUKA KR210 L150 (rtb-data ROS-Industrial URDF) pressing 50 N on a table, 5 cm line, no gains
robot:
  urdf: rtb_data/kuka_kr210/kr210l150.urdf
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [3.0e-05, 0.05238, 0.471949, 1.848017, 1.128699, 0.983777]
environment:
  surface: {type: plane, point: [1.8, 0.2, 1.1999], normal: [0, 0, 1]}
  contact: {type: kelvin_voigt, stiffness: 1.0e5, damping: 200.0}
controller: {type: afsmc, period: 1.0e-3}
references:
  force: {type: minimum_jerk, final: 50.0, duration: 0.5}
  position: {type: line, direction: [0, 1, 0], length: 0.05, duration: 2.0, start_time: 1.0}
simulation: {duration: 6.0, step: 5.0e-4, torque_limits: none}
