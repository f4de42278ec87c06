# The paper's nominal experiment (Figs. 4-5): exact k and L known to the controller.
# Table 1 (robot, k), Table 2 (AFSMC design), F_d = 20 N, x2_d = 0.5 (1 - e^-t).
# Paper geometry (ERRATA): x1 = world x toward the wall at x1e = 0.61 m, x2 = world z.
name: paper_nominal
description: AFSMC on the paper's 2-link arm, exact model (Figs. 4-5)
seed: 0
robot:
  urdf: ../../urdf/two_link_planar.urdf
  frame: tool
  task_axes: [x, z]
initial:
  # ERRATA: at rest, touching the wall with zero force at (0.61, 0), elbow q2 > 0.
  q: [-0.787, 1.574]
  task_position: [0.61, 0.0]
environment:
  surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: linear_spring, stiffness: 1.0e4, unilateral: true}
estimates:
  robot: {link_length_scale: 1.0, mass_scale: 1.0}
  stiffness_scale: 1.0
# The controller that runs is controller.type; its parameters are controllers.<type> (if
# given, else its defaults) updated by the other keys under controller, which apply to every
# controller: `--set controller.type=smc2` runs SMC2 on this bench, `--set controller.K_P0=150`
# changes AFSMC's K_P0.
controller:
  type: afsmc
  period: 2.0e-4
controllers:
  afsmc:  # Table 2
    lambda: 1.0
    gamma: [1.0, 1.0, 1.0]
    K_P0: 1000.0
    K_I0: 10000.0
    e_hat0: 0.5
    theta0: [-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]
    membership: paper_steep
  # The paper gives no gains for its baselines (ERRATA); these are ours, sized for its heavy
  # arm. Left out, every controller derives its gains from its model at q0 (docs: "Gains
  # from the model"); here they are fixed so that the paper's comparisons stay as reported.
  smc1: {lambda: 1.0, K_D: 1000.0, K_p: 20.0}
  smc2: {lambda: 1.0, K_D: 1000.0, K_p: 20.0}
  ideal: {lambda: 1.0, K_D: 1000.0}
  hybrid_pid:
    force_kp: 5.0
    force_ki: 5.0
    force_damping: 600.0
    position_stiffness: 2000.0
    position_damping: 300.0
    position_ki: 0.0
    posture_stiffness: 20.0
    posture_damping: 5.0
  impedance:
    stiffness: 3000.0
    damping: 800.0
    force_ki: 2.0
    inertia_feedforward: false
    posture_stiffness: 20.0
    posture_damping: 5.0
references:
  force: {type: constant, value: 20.0}
  position: {type: exponential, initial: [0.61, 0.0], final: [0.61, 0.5], time_constant: 1.0}
simulation:
  duration: 10.0
  step: 2.0e-4
  integrator: rk4
  on_contact_loss: stop
sensing:
  position: estimated_fk
  force_rate: model
