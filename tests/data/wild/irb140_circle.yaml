# ABB IRB140 (rtb-data, inertials and effort limits added: rtb_data/abb_irb140/irb140_inertial.urdf): wipes a 2 cm
# circle at 40 N on a table with Coulomb friction 0.2, tool down. No gains given. A new user's config.
name: irb140_circle
description: ABB IRB140 (rtb-data URDF, inertials added from its meshes) wiping a 2 cm circle on a table at 40 N, no gains
robot:
  urdf: rtb_data/abb_irb140/irb140_inertial.urdf
  frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, 0.423334, 0.484814, 0.0, 0.662631, 0.0]
environment:
  surface: {type: plane, point: [1.8, 0.0, 1.4999], normal: [0, 0, 1]}
  contact: {type: kelvin_voigt, stiffness: 5.0e4, damping: 100.0, friction: {coulomb: 0.2}}
controller: {type: afsmc, period: 1.0e-3}
references:
  force: {type: minimum_jerk, final: 40.0, duration: 0.5}
  position: {type: circle, direction: [1, 0, 0], radius: 0.02, period: 4.0, ramp_time: 1.0, start_time: 1.0}
simulation: {duration: 6.0, step: 5.0e-4, torque_limits: urdf}
