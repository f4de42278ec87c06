# KUKA LBR iiwa (pybullet_data's kuka_iiwa/model.urdf, vendored in urdf/, n = 7) wiping a
# 4 cm circle on a table at 15 N, tool flange pointing down, orientation held (6D task,
# m = 6 < n = 7). Written as a new user would: no gains, every controller derives its own.
name: kuka_iiwa_circle
description: KUKA iiwa (pybullet_data URDF) wiping a 4 cm circle on a table at 15 N, no gains
robot:
  urdf: ../../urdf/kuka_iiwa.urdf  # pybullet_data kuka_iiwa/model.urdf without its meshes
  frame: lbr_iiwa_link_7
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.0, 0.6, 0.0, -1.4, 0.0, 1.1, 0.0]
  task_position: [0.55, 0.0, 0.45, 0.0, 0.0, 0.0]
environment:
  surface: {type: plane, point: [0.0, 0.0, 0.45], normal: [0.0, 0.0, 1.0]}
  contact:
    type: kelvin_voigt
    stiffness: 2.0e4
    damping: 30.0
    friction: {coulomb: 0.3, viscous: 1.0, regularization_velocity: 1.0e-3}
controller: {type: afsmc, period: 1.0e-3}
references:
  force: {type: minimum_jerk, final: 15.0, duration: 0.5}
  position:
    type: circle
    direction: [1.0, 0.0, 0.0]
    radius: 0.02
    period: 3.0
    ramp_time: 1.0
    start_time: 1.0
simulation: {duration: 8.0, step: 5.0e-4, torque_limits: urdf}
