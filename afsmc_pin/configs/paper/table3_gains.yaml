# Table 3: the ten initial PI gains (K_P0, K_I0) of the AFSMC's robust part, exact k and L.
# The paper gives no horizon. Every peak (x1, F, tau1, tau2) occurs before t = 1 s, so the
# cases run 2 s: twice the time to the last peak, short of the slow force decay that ends
# in contact loss with these low gains (ERRATA 'Contact'). Ḟ both ways (ERRATA): with the
# exact k they differ by the filter's lag, which moves the torque peaks.
name: table3_gains
description: Table 3, max(x1), max(F), max(tau1), max(tau2) for ten (K_P0, K_I0) pairs
base: nominal.yaml
overrides:
  simulation.duration: 2.0
grid:
  sensing.force_rate: [model, filtered_derivative]
cases:
  - {controller.K_P0: 100, controller.K_I0: 100}
  - {controller.K_P0: 150, controller.K_I0: 100}
  - {controller.K_P0: 100, controller.K_I0: 150}
  - {controller.K_P0: 150, controller.K_I0: 150}
  - {controller.K_P0: 300, controller.K_I0: 150}
  - {controller.K_P0: 150, controller.K_I0: 300}
  - {controller.K_P0: 300, controller.K_I0: 300}
  - {controller.K_P0: 450, controller.K_I0: 300}
  - {controller.K_P0: 300, controller.K_I0: 450}
  - {controller.K_P0: 100, controller.K_I0: 450}
