# TALOS's left arm (example-robot-data, gripper locked, n = 6) at a wrist singularity: at
# q = [0.17, 0, -1.57, 0, 0, 0] joints 4 and 6 are aligned (sigma_min(J) = 1e-16 for the 6D
# task). The tool presses 10 N on a wall and draws a 5 cm line along it: J+ is damped the
# whole time, and the damping must grow and shrink smoothly as sigma_min changes.
name: talos_singular_wall
robot:
  example_robot_data: talos_arm
  locked_joints: [gripper_left_joint]
  frame: gripper_left_base_link
  task_axes: [x, y, z, rx, ry, rz]
  # Without the URDF's 1 N·m joint friction: this case is about the singularity.
  friction: {coulomb: 0.0, viscous: 0.0}
initial:
  q: [0.17, 0.0, -1.57, 0.0, 0.0, 0.0]
environment:
  surface: {type: plane, point: [0.3816, 0.0, 0.0], normal: [1.0, 0.0, 0.0]}
  contact: {type: kelvin_voigt, stiffness: 1.0e4, damping: 20.0}
controller: {type: afsmc, period: 1.0e-3}
references:
  force: {type: minimum_jerk, final: 10.0, duration: 0.5}
  position: {type: line, direction: [0.0, 1.0, 0.0], length: 0.05, duration: 2.0, start_time: 0.5}
simulation: {duration: 3.0, step: 5.0e-4, torque_limits: urdf}
