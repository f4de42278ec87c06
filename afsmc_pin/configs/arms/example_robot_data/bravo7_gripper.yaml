# bravo7_gripper from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: bravo7_gripper_press
description: bravo7_gripper (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line,
  no gains given
robot:
  example_robot_data: bravo7_gripper
  locked_joints: {bravo_finger1_joint: 0.0, bravo_finger2_joint: 0.0}
  frame: grasping_poing
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [-0.782371, 1.194865, 1.260217, 0.827251, 1.021753, 1.010461]
environment:
  surface:
    type: plane
    point: [-0.219783, 0.066305, 0.142711]
    normal: [-0.3617, 0.5259, 0.7698]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.5834, 0.5164, -0.6269]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
