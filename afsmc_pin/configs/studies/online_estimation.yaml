# Issue 14: does learning the environment online help when the controller's beliefs are
# wrong? Fig. 6's stiffness cases (k̂ = 0.5k, k, 1.5k, 2k, Ḟ = k̂ẋ) and a wall 5 mm farther
# or nearer than believed, each without and with `estimates.online: {type: rls}`.
# 1 ms step and period (the paper's 0.2 ms changes none of the conclusions; see the docs,
# "Online environment estimation"). Table: examples/online_estimation_tables.py --study two_link.
name: online_estimation
description: Fig. 6 stiffness cases and a wall ±5 mm off, without and with online estimation
base: ../paper/nominal.yaml
overrides:
  controller.period: 1.0e-3
  simulation.step: 1.0e-3
cases:
  - {estimates.stiffness_scale: 1.0}
  - {estimates.stiffness_scale: 0.5}
  - {estimates.stiffness_scale: 1.5}
  - {estimates.stiffness_scale: 2.0}
  - environment.surface.point: [0.615, 0.0, 0.0]
    estimates.surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  - environment.surface.point: [0.605, 0.0, 0.0]
    estimates.surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
grid:
  estimates.online: [null, {type: rls}]
