# Issue 14: the Panda wiping its table (configs/arms/panda_table_circle.yaml) when the
# controller believes the table tilted by 10° about y (through the contact point): the exact
# normal, the tilted belief without online estimation, with k̂ only, and with k̂ and the
# normal learnt online.
# Table: examples/online_estimation_tables.py --study panda.
name: online_estimation_panda
description: Panda table circle, believed normal 10° off, without and with online estimation
base: ../arms/panda_table_circle.yaml
cases:
  - {}
  - estimates.surface: {type: plane, point: [0.45, 0.0, 0.40], normal: [0.17365, 0.0, 0.98481]}
  - estimates.surface: {type: plane, point: [0.45, 0.0, 0.40], normal: [0.17365, 0.0, 0.98481]}
    estimates.online: {type: rls}
  - estimates.surface: {type: plane, point: [0.45, 0.0, 0.40], normal: [0.17365, 0.0, 0.98481]}
    estimates.online: {type: rls, normal: true}
