# Fig. 7: the controller's link lengths are wrong, L̂ = scale·L (its URDF is the true one
# edited with yourdfpy: joint origins and centres of mass scaled), exact k.
# ERRATA: the paper does not say how x is obtained. FK with the estimated model (a real arm)
# moves the x the controller tracks; a direct measurement (motion capture) does not.
# Both are run.
name: fig07_link_length
description: Fig. 7, L̂ in {L, 1.1L, 1.2L}, x from FK with L̂ and measured
base: nominal.yaml
grid:
  sensing.position: [estimated_fk, measured]
  estimates.robot.link_length_scale: [1.0, 1.1, 1.2]
