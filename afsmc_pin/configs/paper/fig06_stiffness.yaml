# Fig. 6: the controller's stiffness estimate k̂ is wrong (the true k = 1e4 N/m, exact L).
# ERRATA: the paper does not say how Ḟ is obtained. With Ḟ = k̂ ẋ the error in k̂ enters
# s_F twice (through K⁺ = 1/k̂ and through Ḟ); differentiating the measured force it enters
# once. Both are run.
name: fig06_stiffness
description: Fig. 6, k̂ in {0.5k, k, 1.5k, 2k}, Ḟ from the model and from the measured force
base: nominal.yaml
grid:
  sensing.force_rate: [model, filtered_derivative]
  estimates.stiffness_scale: [0.5, 1.0, 1.5, 2.0]
