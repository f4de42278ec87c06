<?xml version="1.0"?>
<!-- The paper's 2-link arm (Table 1): point masses m1 = 15.61 kg and m2 = 11.36 kg at the
     link tips, L1 = L2 = 0.432 m, no link inertia about the centre of mass.
     Geometry of the paper (ERRATA): the arm moves in the world x-z plane; x1 = world x
     (horizontal, toward the wall), x2 = world z (vertical), gravity along -z.
     The joint axes are -y so that a positive angle turns the x axis toward +z: joint angles
     are measured from the x1 axis, as eq. (55)'s G encodes. -->
<robot name="two_link_planar">
  <material name="base_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="link_blue"><color rgba="0.20 0.45 0.80 1"/></material>
  <material name="mass_orange"><color rgba="0.95 0.55 0.15 1"/></material>

  <link name="base">
    <visual>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.1"/></geometry>
      <material name="base_grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2000" velocity="10"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.432 0 0" rpy="0 0 0"/>
      <mass value="15.61"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.432"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0.432 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="mass_orange"/>
    </visual>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2000" velocity="10"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.432 0 0" rpy="0 0 0"/>
      <mass value="11.36"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.432"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0.432 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="mass_orange"/>
    </visual>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool"/>
</robot>
