# configs/events/paper_events.yaml with the gains AFSMC derives from its model (no gains
# given) and online estimation of k̂: the same three events on the true world (a 10 ms
# gap of 5 mm at 3 s, a 50 ms sensor dropout at 5 s, stiffness ×5 at 7 s). Recovery per
# event is in metrics.json ("events").
name: paper_events_online
description: "AFSMC, derived gains, online k-hat, on the paper's arm with a gap, a sensor dropout and a ×5 stiffness step"
seed: 0
robot:
  urdf: ../../urdf/two_link_planar.urdf
  frame: tool
  task_axes: [x, z]
initial:
  q: [-0.787, 1.574]
  task_position: [0.61, 0.0]
environment:
  surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: linear_spring, stiffness: 1.0e4, unilateral: true}
estimates:
  online: {type: rls}
controller:
  type: afsmc
  period: 2.0e-4
references:
  force: {type: constant, value: 20.0}
  position: {type: exponential, initial: [0.61, 0.0], final: [0.61, 0.5], time_constant: 1.0}
simulation:
  duration: 10.0
  step: 2.0e-4
  integrator: rk4
  on_contact_loss: stop
sensing:
  position: estimated_fk
  force_rate: model
events:
  - {type: gap, at: 3.0, duration: 0.01, depth: 0.005}
  - {type: sensor_dropout, at: 5.0, duration: 0.05, hold: last}
  - {type: environment, at: 7.0, scale: {stiffness: 5.0}}
