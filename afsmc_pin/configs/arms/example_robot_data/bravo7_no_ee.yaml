# bravo7_no_ee from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: bravo7_no_ee_press
description: bravo7_no_ee (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: bravo7_no_ee
  frame: contact_point
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [1.731852, 0.936447, 0.794888, -0.734797, 1.839776, -0.868555]
environment:
  surface:
    type: plane
    point: [-0.189521, -0.004772, 0.165261]
    normal: [0.6984, 0.2681, -0.6636]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.4831, -0.8607, 0.1607]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
