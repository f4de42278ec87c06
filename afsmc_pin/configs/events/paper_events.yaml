# The paper's nominal experiment (configs/paper/nominal.yaml) with three scheduled events,
# applied by the simulator to the true world (the controller's beliefs stay as they are):
#  - t = 3 s: the wall withdraws by 5 mm for 10 ms (the tool crosses a gap; contact opens),
#  - t = 5 s: the force sensor drops out for 50 ms (it repeats its last value),
#  - t = 7 s: the stiffness steps ×5 (foam → wood) and stays.
# What happens per event is in metrics.json ("events") and in the docs, "Scheduled events".
name: paper_events
description: "AFSMC on the paper's arm with scheduled faults - a 10 ms gap, a ×5 stiffness step, a 50 ms sensor dropout"
seed: 0
robot:
  urdf: ../../urdf/two_link_planar.urdf
  frame: tool
  task_axes: [x, z]
initial:
  # ERRATA: at rest, touching the wall with zero force at (0.61, 0), elbow q2 > 0.
  q: [-0.787, 1.574]
  task_position: [0.61, 0.0]
environment:
  surface: {type: plane, point: [0.61, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  contact: {type: linear_spring, stiffness: 1.0e4, unilateral: true}
estimates:
  robot: {link_length_scale: 1.0, mass_scale: 1.0}
  stiffness_scale: 1.0
# The controller that runs is controller.type; its parameters are controllers.<type> (if
# given, else its defaults) updated by the other keys under controller, which apply to every
# controller: `--set controller.type=smc2` runs SMC2 on this bench, `--set controller.K_P0=150`
# changes AFSMC's K_P0.
controller:
  type: afsmc
  period: 2.0e-4
controllers:
  afsmc:  # Table 2
    lambda: 1.0
    gamma: [1.0, 1.0, 1.0]
    K_P0: 1000.0
    K_I0: 10000.0
    e_hat0: 0.5
    theta0: [-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]
    membership: paper_steep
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
