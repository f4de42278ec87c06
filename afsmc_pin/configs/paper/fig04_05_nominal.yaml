# Figs. 4-5: exact k and L. Fig. 4: x1, x2 and the force; Fig. 5: joint angles and torques.
# ERRATA: how Ḟ is obtained is not given; with the exact k the two readings differ only by
# the filter's lag, both are run.
name: fig04_05_nominal
description: Figs. 4-5, AFSMC with the exact model, Ḟ from the model and from the measured force
base: nominal.yaml
grid:
  sensing.force_rate: [model, filtered_derivative]
