# Issues 14 and 23: the environment changes at t = 5 s and stays changed, on the paper's arm
# at 1 ms: the stiffness steps ×5 (the tool moves from foam onto wood), ×0.2 (wood to
# foam), or the wall moves 5 mm toward the arm (the force jumps by 50 N at the same k).
# Each with Table 2's gains and with the gains AFSMC derives from its model
# (`controllers.afsmc: {}`), each without and with online estimation. The table (k̂ and
# force recovery after the change, against the targets of issue 23):
#   python examples/online_estimation_tables.py --study step
name: online_stiffness_step
description: stiffness ×5, ×0.2 or the wall moved 5 mm at 5 s; Table 2 and derived gains, k̂ fixed or online
base: ../paper/nominal.yaml
overrides:
  controller.period: 1.0e-3
  simulation.step: 1.0e-3
  simulation.duration: 16.0
cases:
  - {events: [{type: environment, at: 5.0, scale: {stiffness: 5.0}}]}
  - {events: [{type: environment, at: 5.0, scale: {stiffness: 5.0}}], controllers.afsmc: {}}
  - {events: [{type: environment, at: 5.0, scale: {stiffness: 0.2}}]}
  - {events: [{type: environment, at: 5.0, scale: {stiffness: 0.2}}], controllers.afsmc: {}}
  - {events: [{type: environment, at: 5.0, set: {point: [0.605, 0.0, 0.0]}}]}
  - {events: [{type: environment, at: 5.0, set: {point: [0.605, 0.0, 0.0]}}], controllers.afsmc: {}}
grid:
  estimates.online: [null, {type: rls}]
