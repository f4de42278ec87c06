# Issue 14: the stiffness steps ×5 at t = 5 s (the tool moves from foam onto wood), on the
# paper's arm at 1 ms, with Table 2's gains and with the gains AFSMC derives from its model
# (`controllers.afsmc: {}`), each without and with online estimation. Table (k̂ tracking
# time, force band after the step): examples/online_estimation_tables.py --study step.
name: online_stiffness_step
description: stiffness ×5 at 5 s, Table 2 and derived gains, without and with online estimation
base: ../paper/nominal.yaml
overrides:
  controller.period: 1.0e-3
  simulation.step: 1.0e-3
  simulation.duration: 16.0
  events: [{type: environment, at: 5.0, scale: {stiffness: 5.0}}]
cases:
  - {}
  - {controllers.afsmc: {}}
grid:
  estimates.online: [null, {type: rls}]
