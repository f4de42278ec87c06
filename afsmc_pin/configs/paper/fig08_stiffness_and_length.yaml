# Fig. 8: k̂ and L̂ wrong at once, at the levels of Figs. 6 and 7 paired (1.5k with 1.1L,
# 2k with 1.2L), so each case compares with its separate-uncertainty counterparts.
# Both ERRATA readings of Ḟ (model / filtered derivative) and of x (FK with L̂ / measured).
name: fig08_stiffness_and_length
description: Fig. 8, (k̂, L̂) in {(1.5k, 1.1L), (2k, 1.2L)}, every Ḟ and x reading
base: nominal.yaml
cases:
  - {estimates.stiffness_scale: 1.5, estimates.robot.link_length_scale: 1.1}
  - {estimates.stiffness_scale: 2.0, estimates.robot.link_length_scale: 1.2}
grid:
  sensing.force_rate: [model, filtered_derivative]
  sensing.position: [estimated_fk, measured]
