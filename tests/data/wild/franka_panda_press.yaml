# Franka Panda (pybullet_data, n = 7: massless flange and grasp target with a 0.1 kg·m² inertia), from its unedited URDF: presses 10 N along its tool axis on a plane 0.1 mm
# beyond the tool's start point, then draws a 3 cm line, orientation held. No gains given.
name: franka_panda_press
description: Franka Panda from pybullet_data pressing 10 N, 3 cm line, no gains given
robot:
  urdf: pybullet_data/franka_panda/panda.urdf
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}
  frame: panda_grasptarget
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-0.364455, -1.056517, 0.143716, -2.281709, -0.003407, 1.200774, -0.728546]
environment:
  surface: {type: plane, point: [0.182486, -0.027286, 0.551365], normal: [0.0646, 0.114, 0.9914]}
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position: {type: line, direction: [0.3417, 0.9309, -0.1293], length: 0.03, duration: 2.0, start_time: 1.0}
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
