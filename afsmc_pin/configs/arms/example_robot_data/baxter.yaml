# baxter's left arm from example-robot-data, n = 7 (the head, the right arm and the grippers
# locked): presses 10 N down on a table 0.1 mm below the gripper's start point, then draws a
# 3 cm line. No gains: every controller derives its own from its model at q0 (docs: "Gains
# from the model").
name: baxter_left_press
description: baxter left arm (example-robot-data) pressing 10 N on a table, 3 cm line, no gains given
robot:
  example_robot_data: baxter
  frame: left_gripper
  locked_joints: [head_pan, l_gripper_l_finger_joint, l_gripper_r_finger_joint, right_s0, right_s1,
    right_e0, right_e1, right_w0, right_w1, right_w2, r_gripper_l_finger_joint,
    r_gripper_r_finger_joint]
  task_axes: [x, y, z]
initial:
  q: [0.0, -0.5, 0.0, 1.5, 0.0, 0.6, 0.0]
environment:
  surface: {type: plane, point: [0.4914, 0.6864, -0.1934], normal: [0, 0, 1]}
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
controller: {type: afsmc, period: 0.001}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position: {type: line, direction: [1, 0, 0], length: 0.03, duration: 2.0, start_time: 1.0}
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
