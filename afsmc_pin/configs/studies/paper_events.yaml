# The three events of configs/events/paper_events.yaml (a 10 ms gap of 5 mm at 3 s, a 50 ms
# sensor dropout at 5 s, stiffness ×5 at 7 s) with Table 2's gains and with the derived
# gains (configs/events/paper_events_online.yaml is that twin, with k̂ online), each with
# k̂ fixed and online. Table (error peak and recovery to ±5 % per event):
#   python examples/online_estimation_tables.py --study events
name: paper_events
description: the paper's events, Table 2 and derived gains, k̂ fixed and online
base: ../events/paper_events.yaml
cases:
  - {}
  - {controllers.afsmc: {}}
grid:
  estimates.online: [null, {type: rls}]
