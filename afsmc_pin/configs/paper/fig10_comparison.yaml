# The paper's Fig. 10: AFSMC against the model-based SMC1 (sign) and SMC2 (sigmoid) when the
# system is "almost known" (section 4). The paper does not say how wrong the model is
# (ERRATA); here every controller believes k̂ = 1.5 k, L̂ = 1.1 L and masses x0.9, so the
# model-based laws (SMC1, SMC2, ideal, and the baselines' gravity compensation) use a wrong
# M, C, G and AFSMC a wrong J and K̂. Everything else is the nominal case (Figs. 4-5).
#   afsmc-pin compare configs/paper/fig10_comparison.yaml
#   afsmc-pin run configs/paper/fig10_comparison.yaml --set controller.type=smc1
name: paper_fig10
description: AFSMC vs SMC1, SMC2 (and the ideal law and classical baselines), uncertain model
seed: 0
robot:
  urdf: ../../urdf/two_link_planar.urdf
  frame: tool
  task_axes: [x, z]
initial:
  q: [-0.787, 1.574]
  task_position: [0.61, 0.0]
environment:
  surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: linear_spring, stiffness: 1.0e4, unilateral: true}
estimates:
  robot: {link_length_scale: 1.1, mass_scale: 0.9}
  stiffness_scale: 1.5
# controller.type picks the one `afsmc-pin run` runs; the keys under controller (the period)
# apply to every controller of `controllers`, which `afsmc-pin compare` runs in this order.
controller:
  type: afsmc
  period: 2.0e-4
controllers:
  afsmc:  # Table 2, written out: left out, θ0 and the gains would come from the model
    lambda: 1.0
    gamma: [1.0, 1.0, 1.0]
    K_P0: 1000.0
    K_I0: 10000.0
    e_hat0: 0.5
    theta0: [-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]
    membership: paper_steep
  smc1: {lambda: 1.0, K_D: 1000.0, K_p: 20.0, switching: sign}  # eq. (25), φ = sign
  smc2: {lambda: 1.0, K_D: 1000.0, K_p: 20.0, switching: tanh, boundary_layer: 0.05}
  ideal: {lambda: 1.0, K_D: 1000.0}  # eq. (22): SMC with K_p = 0
  hybrid_pid: {force_kp: 5.0, force_ki: 5.0, force_damping: 600.0, position_ki: 0.0}
  impedance: {stiffness: 3000.0, damping: 800.0, force_ki: 2.0, inertia_feedforward: false}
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
