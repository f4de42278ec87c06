# A short panda run for the viewer tests: the hand's TCP pressing down on a table (plane z = 0.3),
# fingers locked. Only its log matters to the tests (robot meshes, surface, force, paths).
name: viz_panda_table
robot:
  example_robot_data: panda
  locked_joints: [panda_finger_joint1, panda_finger_joint2]
  frame: panda_hand_tcp
  task_axes: [x, y, z]
initial:
  q: [0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785]
  task_position: [0.46, 0.0, 0.3]
environment:
  surface: {type: plane, point: [0.0, 0.0, 0.3], normal: [0.0, 0.0, 1.0]}
  contact: {type: linear_spring, stiffness: 5.0e3}
controller:
  type: impedance
  period: 1.0e-3
references:
  force: {type: exponential, initial: 0.0, final: 10.0, time_constant: 0.2}
  position: {type: exponential, initial: [0.46, 0.0, 0.3], final: [0.46, 0.2, 0.3], time_constant: 0.3}
simulation:
  duration: 0.5
  step: 1.0e-3
  on_contact_loss: continue
