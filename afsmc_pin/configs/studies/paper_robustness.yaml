# The paper's question, as a Monte Carlo study: how do AFSMC, SMC2 and the ideal law (eq. 22)
# fare when the environment and the arm are not what the controller believes? On the same
# draws: the true wall stiffness k ~ lognormal around 10^4 N/m (sigma 0.5: 95 % of the draws
# within x0.38..x2.7) while the controller keeps k^ = 10^4 N/m; the wall 5 mm nearer or
# farther than the controller believes (x^_e = 0.61 m + U(-5, 5) mm); the controller's model
# masses within +-20 % and link lengths within +-5 % of the true arm's; white noise of
# sigma 0.2 N on the measured force (a new realisation per sample).
# Runs are 4 s at a 1 ms plant step and control period (as `reproduce --quick`), so 500
# samples x 3 controllers take about 40 min on 2 workers; the steady-state window is the
# last 2 s.
name: paper_robustness
description: AFSMC vs SMC2 vs ideal on the paper's arm; k, wall, masses, lengths uncertain; force noise
base: ../paper/nominal.yaml
samples: 500
seed: 2026
controllers: [afsmc, smc2, ideal]
overrides:
  simulation.duration: 4.0
  simulation.step: 1.0e-3
  controller.period: 1.0e-3
  estimates.stiffness: 1.0e+4
  estimates.surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  sensing.force_noise_std: 0.2
parameters:
  environment.contact.stiffness: {distribution: lognormal, median: 1.0e+4, sigma: 0.5}
  estimates.surface.point: {distribution: uniform, low: -0.005, high: 0.005, apply: add, elements: [0]}
  estimates.robot.mass_scale: {distribution: uniform, low: 0.8, high: 1.2}
  estimates.robot.link_length_scale: {distribution: uniform, low: 0.95, high: 1.05}
# Success: the run completes (contact kept), the force stays within 1 N (5 % of F_d = 20 N)
# on average over the last 2 s, and overshoots by at most 20 %.
criteria:
  - status == completed
  - force_steady_mean_abs_error_N <= 1.0
  - force_overshoot_percent <= 20
metrics:
  - force_steady_mean_abs_error_N
  - force_overshoot_percent
  - force_max_N
  - torque_max_abs_Nm[1]
worst_cases: 3
