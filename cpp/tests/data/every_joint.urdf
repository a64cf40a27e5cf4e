<?xml version="1.0"?>
<!-- Test fixture for legible's URDF loader: every joint type (fixed, revolute, continuous,
     prismatic), non-trivial origins and axes, a branching tree with two tips (l_hand, r_tip),
     a fixed head on the torso, a moving antenna and a table that are not on any chain, and mesh
     collision geometry by package:// and by relative path (with a scale). -->
<robot name="every_joint">
  <link name="ground"/>
  <joint name="ground_to_base" type="fixed">
    <parent link="ground"/><child link="base"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.5"/>
  </joint>
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.4 0.3 0.1"/></geometry></collision>
  </link>
  <joint name="j_torso" type="revolute">
    <parent link="base"/><child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="1" velocity="1"/>
  </joint>
  <link name="torso">
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.1" length="0.5"/></geometry></collision>
  </link>
  <joint name="head_joint" type="fixed">
    <parent link="torso"/><child link="head"/>
    <origin xyz="0 0 0.65"/>
  </joint>
  <link name="head">
    <collision><geometry><sphere radius="0.09"/></geometry></collision>
  </link>
  <joint name="antenna_joint" type="revolute">
    <parent link="head"/><child link="antenna"/>
    <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="antenna"/>
  <joint name="l_shoulder" type="revolute">
    <parent link="torso"/><child link="l_upper"/>
    <origin xyz="0 0.2 0.5" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="l_upper">
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <joint name="l_elbow" type="continuous">
    <parent link="l_upper"/><child link="l_fore"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 0 0"/>
  </joint>
  <link name="l_fore">
    <collision><origin xyz="0 0 0.12" rpy="0.2 0.1 0"/><geometry><box size="0.05 0.06 0.24"/></geometry></collision>
  </link>
  <joint name="l_slide" type="prismatic">
    <parent link="l_fore"/><child link="l_wrist"/>
    <origin xyz="0 0 0.25" rpy="0 0.4 0"/><axis xyz="0 0 2"/>
    <limit lower="0" upper="0.1" effort="1" velocity="1"/>
  </joint>
  <link name="l_wrist">
    <collision><origin xyz="0 0 0.02"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="l_hand_joint" type="fixed">
    <parent link="l_wrist"/><child link="l_hand"/>
    <origin xyz="0 0 0.08" rpy="0 0 1.0"/>
  </joint>
  <link name="l_hand">
    <collision>
      <origin xyz="0 0 -0.02"/>
      <geometry><mesh filename="package://fixture_pkg/meshes/cube_binary.stl" scale="0.05 0.05 0.1"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder" type="revolute">
    <parent link="torso"/><child link="r_upper"/>
    <origin xyz="0 -0.2 0.5" rpy="-0.3 0.1 0.2"/><axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <link name="r_upper">
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <joint name="r_elbow" type="continuous">
    <parent link="r_upper"/><child link="r_tip"/>
    <origin xyz="0 0 0.3"/><axis xyz="0.6 0 0.8"/>
  </joint>
  <link name="r_tip">
    <collision>
      <origin xyz="0 0 0.05" rpy="0.5 0 0"/>
      <geometry><mesh filename="fixture_pkg/meshes/cube.obj" scale="0.04 0.04 0.12"/></geometry>
    </collision>
  </link>
  <joint name="table_joint" type="fixed">
    <parent link="ground"/><child link="table"/>
    <origin xyz="1 0 0.4"/>
  </joint>
  <link name="table">
    <collision><geometry><box size="1 1 0.05"/></geometry></collision>
  </link>
</robot>
