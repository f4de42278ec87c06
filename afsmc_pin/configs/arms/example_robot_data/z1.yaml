# z1 from example-robot-data, n = 6: presses 10 N along its tool axis on a plane
# 0.1 mm beyond the tool's start point, then draws a 3 cm line, orientation held. No gains: every
# controller derives its own from its model at q0 (docs: "Gains from the model").
name: z1_press
description: z1 (example-robot-data) pressing 10 N along its tool axis on a plane, 3 cm line, no gains
  given
robot:
  example_robot_data: z1
  locked_joints: {jointGripper: 0.0}
  frame: gripperStator
  task_axes: [x, y, z, rx, ry, rz]
initial:
  q: [0.294377, 2.184648, -0.803126, 0.893803, 0.003975, -0.608775]
environment:
  surface:
    type: plane
    point: [0.180196, 0.055109, 0.056489]
    normal: [-0.4336, -0.729, 0.5296]
  contact: {type: kelvin_voigt, stiffness: 10000.0, damping: 20.0}
# The URDF declares joint friction (<dynamics friction damping>): the plant has it, the
# controller's model reads it, and the controller compensates it (docs: "Joint friction").
controller: {type: afsmc, period: 0.001, friction_compensation: true}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position:
    type: line
    direction: [-0.621, -0.1841, -0.7619]
    length: 0.03
    duration: 2.0
    start_time: 1.0
simulation: {duration: 6.0, step: 0.0005, torque_limits: urdf}
