# A redundant planar arm (n = 3) on the paper's wall task (m = 2): press 20 N on the wall at
# x = 0.6 m while the tool climbs 0.3 m; the elbow's self-motion (the null space of J) is held
# at the initial posture by the J- s_q term of eq. (16) (controller.posture_term: false
# drops the term: the arm then folds under gravity within 0.2 s and loses the wall).
name: planar3_wall
description: AFSMC on the planar 3-link arm, wall contact, posture held in the null space
seed: 0
robot:
  urdf: ../../urdf/planar3.urdf
  frame: tool
  task_axes: [x, z]
initial:
  q: [-0.9, 1.4, 0.6]
  task_position: [0.6, 0.0]
environment:
  surface: {type: plane, point: [0.6, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: linear_spring, stiffness: 1.0e4}
controller:
  type: afsmc
  period: 1.0e-3
references:
  force: {type: constant, value: 20.0}
  position: {type: exponential, final: [0.6, 0.3], time_constant: 1.0}
simulation:
  duration: 10.0
  step: 5.0e-4
  torque_limits: urdf
