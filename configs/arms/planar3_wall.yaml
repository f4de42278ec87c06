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
controllers:
  afsmc:
    lambda: 5.0
    # Per-joint gains K_P0_j = 500 1/s / (M^-1(q0))_jj: the inertia joint j feels with the
    # other joints free is (0.62, 0.20, 0.020) kg m^2, so one gain for all would make the
    # light wrist unstable at 1 kHz. K_I0 = 10 K_P0 as in Table 2. The paper's theta0
    # (+-7.5 N m) is sized for its heavy arm; on the wrist it chatters, so theta starts at 0.
    K_P0: [569, 101, 9.92]
    K_I0: [5690, 1010, 99.2]
    theta0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
references:
  force: {type: constant, value: 20.0}
  position: {type: exponential, final: [0.6, 0.3], time_constant: 1.0}
simulation:
  duration: 10.0
  step: 5.0e-4
  torque_limits: urdf
