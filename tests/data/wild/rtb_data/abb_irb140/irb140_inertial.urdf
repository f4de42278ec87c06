<?xml version="1.0" ?>
<!-- MODIFIED COPY of rtb-data 2.0.0's rtbdata/xacro/abb_irb140_description/urdf/irb140.urdf
     (ROS-Industrial abb_irb140_support, MIT: ../LICENSE). The original has no <inertial>
     at all and effort="0" on every joint. Changed here, and nothing else: one <inertial> per
     link computed from the link's collision mesh with trimesh at a uniform 400 kg/m^3 (mass,
     centre of mass, inertia about it), and effort limits 8000, 8000, 3000, 600, 600, 300 N m.
     These are a newcomer's estimates for control tests, not ABB's data (rtb-data's model is
     also 3 m tall where the real IRB140 is about 0.7 m). -->

<robot name="abb_irb140" xmlns:xacro="http://ros.org/wiki/xacro">
  <link name="base_link">
    <inertial><origin xyz="-0.32299 0.00158 0.23592" rpy="0 0 0"/><mass value="302.8979"/><inertia ixx="39.5382" ixy="-0.00380335" ixz="2.77815" iyy="63.2892" iyz="0.31895" izz="93.2578"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/base_link.stl"/>
      </geometry>
      <material name="abb_orange">
        <color rgba="1 0.43 0 1"/>
      </material>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/base_link.stl"/>
      </geometry>
      <material name="yellow">
        <color rgba="0 1 1 1"/>
      </material>
    </collision>
  </link>
  <link name="link_1">
    <inertial><origin xyz="0.11065 0.17250 1.03702" rpy="0 0 0"/><mass value="397.5725"/><inertia ixx="90.7129" ixy="-0.264178" ixz="-9.34886" iyy="82.2458" iyz="-12.2817" izz="81.4501"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_1.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_1.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="link_2">
    <inertial><origin xyz="-0.04271 -0.36391 0.78649" rpy="0 0 0"/><mass value="185.0331"/><inertia ixx="58.9226" ixy="0.195266" ixz="-0.692093" iyy="49.7524" iyz="6.80166" izz="17.002"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="-0.28 0 -1.38"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_2.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.28 0 -1.38"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_2.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="link_3">
    <inertial><origin xyz="0.06883 0.02985 -0.01932" rpy="0 0 0"/><mass value="192.3357"/><inertia ixx="12.0942" ixy="1.09246" ixz="0.700726" iyy="34.1306" iyz="0.137563" izz="31.0383"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="-0.28 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_3.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.28 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_3.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="link_4">
    <inertial><origin xyz="1.22222 -0.00480 -0.00251" rpy="0 0 0"/><mass value="43.1176"/><inertia ixx="1.30429" ixy="0.0775754" ixz="-0.0223774" iyy="2.7431" iyz="0.00120475" izz="3.07387"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="-0.28 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_4.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-0.28 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_4.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="link_5">
    <inertial><origin xyz="0.00168 0.00198 0.00319" rpy="0 0 0"/><mass value="4.3747"/><inertia ixx="0.035934" ixy="1.81225e-07" ixz="1.98869e-05" iyy="0.0604439" iyz="-6.13213e-06" izz="0.0360746"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="-1.77 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_5.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-1.77 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_5.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="link_6">
    <inertial><origin xyz="0.20716 0.00002 0.00230" rpy="0 0 0"/><mass value="0.6247"/><inertia ixx="0.00222667" ixy="-2.22481e-07" ixz="1.6134e-05" iyy="0.00228873" iyz="8.55369e-08" izz="0.00233122"/></inertial>
    <visual>
      <origin rpy="0 0 0" xyz="-1.77 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/visual/link_6.stl"/>
      </geometry>
      <material name="abb_orange"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="-1.77 0 -2.8"/>
      <geometry>
        <mesh filename="package://abb_irb140_support/meshes/irb140/collision/link_6.stl"/>
      </geometry>
      <material name="yellow"/>
    </collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit effort="8000" lower="-3.1416" upper="3.1416" velocity="2.618"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin rpy="0 0 0" xyz="0.28 0 1.38"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit effort="8000" lower="-1.7453" upper="1.9199" velocity="2.618"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 1.42"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit effort="3000" lower="-1.0472" upper="1.1345" velocity="2.618"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="1 0 0"/>
    <limit effort="600" lower="-3.49" upper="3.49" velocity="6.2832"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin rpy="0 0 0" xyz="1.49 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit effort="600" lower="-2.0944" upper="2.0944" velocity="6.2832"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin rpy="0 0 0" xyz="0 0 0.02"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="1 0 0"/>
    <limit effort="300" lower="-6.9813" upper="6.9813" velocity="7.854"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin rpy="0 1.57079632679 0" xyz="0 0 0"/>
  </joint>
  <link name="base"/>
  <joint name="base_link-base" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>
</robot>

