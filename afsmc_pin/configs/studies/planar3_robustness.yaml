# A redundant arm (planar 3-link, n = 3 > m = 2) on the wall task: the elbow's self-motion
# is held in the null space of J (eq. 16). Uncertain: the true stiffness (lognormal around
# 10^4 N/m, sigma 0.5; the controller keeps k^ = 10^4), the controller's wall position
# (+-5 mm), its model's masses (+-20 %) and link lengths (+-5 %), and the force noise
# (truncated normal, mean 0.2 N, within 0..0.5 N). Criteria: completed, force within 2 N
# (10 % of F_d) on average over the last 2 s, and the posture's null-space error within
# 0.2 rad. (In 4 s the force is still converging: the nominal run's mean error over the
# last 2 s is about 1.4 N.)
name: planar3_robustness
description: AFSMC on the redundant planar 3-link arm, wall contact; k, wall, masses, lengths, noise uncertain
base: ../arms/planar3_wall.yaml
samples: 200
seed: 7
overrides:
  simulation.duration: 4.0
  simulation.step: 5.0e-4
  estimates.stiffness: 1.0e+4
  estimates.surface: {type: plane, point: [0.6, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
parameters:
  environment.contact.stiffness: {distribution: lognormal, median: 1.0e+4, sigma: 0.5}
  estimates.surface.point: {distribution: uniform, low: -0.005, high: 0.005, apply: add, elements: [0]}
  estimates.robot.mass_scale: {distribution: uniform, low: 0.8, high: 1.2}
  estimates.robot.link_length_scale: {distribution: uniform, low: 0.95, high: 1.05}
  sensing.force_noise_std: {distribution: truncated_normal, mean: 0.2, std: 0.1, low: 0.0, high: 0.5}
criteria:
  - status == completed
  - force_steady_mean_abs_error_N <= 2.0
  - null_space_posture_error_max_rad <= 0.2
metrics:
  - force_steady_mean_abs_error_N
  - force_overshoot_percent
  - null_space_posture_error_max_rad
worst_cases: 3
