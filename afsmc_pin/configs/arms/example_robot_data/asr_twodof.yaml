# asr_twodof from example-robot-data, n = 2 (a small planar arm, no gravity in its plane):
# presses 5 N along x on a plane 0.1 mm beyond the tip's start point, then draws a 1 cm line
# along y. No gains: every controller derives its own from its model at q0 (docs: "Gains
# from the model").
name: asr_twodof_press
description: asr_twodof (example-robot-data) pressing 5 N on a plane, 1 cm line, no gains given
robot:
  example_robot_data: asr_twodof
  frame: Tip
  task_axes: [x, y]
initial:
  q: [0.3, 1.6]
environment:
  surface: {type: plane, point: [0.08937, 0, 0], normal: [1, 0, 0]}
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 5.0, duration: 0.5}
  position: {type: line, direction: [0, 1, 0], length: 0.01, duration: 2.0, start_time: 1.0}
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
