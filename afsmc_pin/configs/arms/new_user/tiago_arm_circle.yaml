# TIAGo's 7-joint arm (example-robot-data tiago_no_hand; torso, head and wheels locked), written
# as a new user would: a pose from a joint sweep with the tool (arm_tool_link's x axis) pointing
# down, the table 0.1 mm below the tool, a 4 cm circle at 10 N, orientation held, no gains.
# The plant's joints have what a real 7-joint arm has and the URDF does not say: 1 N·m of
# Coulomb friction, 0.1 N·m·s/rad of viscous friction and 0.1 kg·m² of rotor inertia on every
# joint. The controller's model is the URDF's (the friction its <dynamics> declare, no
# armature) unless estimates.robot says more.
name: tiago_arm_circle
description: TIAGo arm, 4 cm circle on a table at 10 N, joint friction and armature on the plant, no gains
robot:
  example_robot_data: tiago_no_hand
  locked_joints:
    {torso_lift_joint: 0.15, head_1_joint: 0.0, head_2_joint: 0.0, wheel_left_joint: 0.0,
     wheel_right_joint: 0.0}
  frame: arm_tool_link
  task_axes: [x, y, z, rx, ry, rz]
  friction: {coulomb: 1.0, viscous: 0.1}
  armature: 0.1
initial:
  q: [2.1948, 0.054, 0.1762, 1.9774, 1.3794, 0.3321, 1.1631]
environment:
  surface: {type: plane, point: [0.4009, 0.1798, 0.5127], normal: [0.0, 0.0, 1.0]}
  contact: {type: kelvin_voigt, stiffness: 1.0e4, damping: 20.0}
controller: {type: afsmc, period: 1.0e-3}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: circle
    direction: [1.0, 0.0, 0.0]
    radius: 0.02
    period: 2.0
    ramp_time: 1.0
    start_time: 1.0
simulation: {duration: 10.0, step: 5.0e-4, torque_limits: urdf}
