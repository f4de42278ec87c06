# UFactory xArm6 (pybullet_data, n = 6: link2 and link3 break the triangle inequality), from its unedited URDF: presses 10 N along its tool axis on a plane 0.1 mm
# beyond the tool's start point, then draws a 3 cm line, orientation held. No gains given.
name: xarm6_press
description: UFactory xArm6 from pybullet_data pressing 10 N, 3 cm line, no gains given
robot:
  urdf: pybullet_data/xarm/xarm6_robot.urdf
  frame: link6
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, -0.3, -0.9, 0.0, 1.2, 0.0]
environment:
  surface: {type: plane, point: [0.390341, 0.0, 0.405629], normal: [0.0, 0.0, 1.0]}
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position: {type: line, direction: [0.0, 1.0, 0.0], length: 0.03, duration: 2.0, start_time: 1.0}
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
