# The xArm 7 pose the example config had before commit b1de8b2: joint 2 at 0.04 rad, so the
# axes of joints 1 and 3 nearly align. Per-joint gains leave a velocity-loop mode at 2.5 1/s
# (against 500 1/s): per-joint AFSMC (controller.coordinates=joints) leaves the table at
# 1.55 s, per-joint SMC1/SMC2/ideal at 1.48-1.56 s with the friction uncompensated; the
# derived inertia coordinates of every sliding-mode law hold it (docs/theory/aligned_axes.md).
name: xarm7_aligned
description: xarm7 where joints 1 and 3 nearly align (joint 2 at 0.04 rad), 10 N on a plane, 3 cm line, no gains
robot:
  example_robot_data: xarm7
  frame: link_eef
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.644043, 0.044134, -0.114073, 0.761906, -0.641414, 0.767571, 1.880985]
environment:
  surface:
    type: plane
    point: [0.367981, 0.206726, 0.251436]
    normal: [-0.2593, 0.3349, 0.9059]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
# The URDF declares joint friction (<dynamics friction damping>): the plant has it, the
# controller's model reads it, and the controller compensates it, as arms/example_robot_data/
# xarm7 does (uncompensated, AFSMC's torques on joints 1 and 3 grew 2 -> 12 N m over 110 s and
# the force was lost at 119 s; compensated it holds 120 s within 0.037 N).
controller: {type: afsmc, period: 0.001, friction_compensation: true}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [0.5867, -0.6904, 0.4232]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
