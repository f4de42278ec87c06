# Fig. 9: the sliding-surface slope λ of eq. (13), exact k and L. The paper plots
# λ in {0.1, 0.5, 1, 2} and says the trend goes on above 2 until the loop becomes unstable
# at λ ≈ 4. The larger values look for that limit: a run counts as unstable when it
# diverges (a guard fires) or loses contact. They settle within 2 s, so they run 3 s.
name: fig09_lambda
description: Fig. 9, λ from 0.1 to 2, then larger until the loop becomes unstable
base: nominal.yaml
cases:
  - {controller.lambda: 0.1}
  - {controller.lambda: 0.5}
  - {controller.lambda: 1.0}
  - {controller.lambda: 2.0}
  - {controller.lambda: 3.0, simulation.duration: 3.0}
  - {controller.lambda: 4.0, simulation.duration: 3.0}
  - {controller.lambda: 8.0, simulation.duration: 3.0}
  - {controller.lambda: 16.0, simulation.duration: 3.0}
  - {controller.lambda: 32.0, simulation.duration: 3.0}
  - {controller.lambda: 64.0, simulation.duration: 3.0}
  - {controller.lambda: 128.0, simulation.duration: 3.0}
