<?xml version="1.0"?>
<!-- The project's own 7-DOF Barrett WAM model for legible, written from the standard
     Denavit-Hartenberg table in shared/data/wam7.md (theta_i = q_i, no offsets).
     Frames: wam_base is DH frame 0 (joint 1's frame, at the shoulder centre; the housing and
     mount extend 0.346 m below it). URDF link i is DH frame i-1 turned by q_i about its z axis,
     so joint i+1 sits at Tz(d_i) Tx(a_i) Rx(alpha_i) in link i, and link i's origin is DH
     origin i-1. wam_link7 is DH frame 6 turned by q7; the flange (DH frame 7) lies 0.0609 m up
     its z axis, and the tool point wam_hand 0.13 m beyond the flange with the flange's axes.
     At q = 0 the flange is 0.9109 m straight above wam_base. Collision shapes are primitives
     with the radii of wam7.md, leaving gaps between non-adjacent links at q = 0. -->
<robot name="wam7">
  <!-- base mount below the shoulder housing -->
  <link name="wam_base">
    <collision>
      <origin xyz="0 0 -0.273" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.146"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder housing (turns with joint 1) -->
  <link name="wam_link1">
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder pitch body -->
  <link name="wam_link2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="2.0"/>
  </joint>
  <!-- upper arm, 0.55 m from the shoulder to the elbow -->
  <link name="wam_link3">
    <collision>
      <origin xyz="0 0 0.31" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.38"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2.0"/>
  </joint>
  <!-- elbow -->
  <link name="wam_link4">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="30" velocity="2.0"/>
  </joint>
  <!-- forearm, 0.3 m from the elbow to the wrist -->
  <link name="wam_link5">
    <collision>
      <origin xyz="0 0 0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist -->
  <link name="wam_link6">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="wam_joint7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist roll and flange -->
  <link name="wam_link7">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wam_hand_joint" type="fixed">
    <parent link="wam_link7"/>
    <child link="wam_hand"/>
    <origin xyz="0 0 0.1909" rpy="0 0 0"/>
  </joint>
  <!-- a simple hand: palm box on the flange and three fingers -->
  <link name="wam_hand">
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.03 0 -0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.03 0.025 -0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.07"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.03 -0.025 -0.035" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.07"/></geometry>
    </collision>
  </link>
</robot>
