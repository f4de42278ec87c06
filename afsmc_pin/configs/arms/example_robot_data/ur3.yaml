# ur3 from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: ur3_press
description: ur3 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: ur3
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.81092, 0.791204, -1.792819, -0.783062, -1.630976, -0.490575]
environment:
  surface:
    type: plane
    point: [0.351628, 0.521312, 0.057021]
    normal: [-0.1895, -0.1122, 0.9754]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.9476, -0.2809, 0.1518]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
