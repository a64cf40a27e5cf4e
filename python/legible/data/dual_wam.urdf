<?xml version="1.0"?>
<!-- Two of legible's WAM arms (wam7.urdf, names prefixed left_ / right_) on a torso, as on
     HERB: each arm's base frame (its shoulder centre) sits at (0.22, +-0.14, 0.346) m in the
     torso frame, so the bottom of each shoulder housing is level with the torso origin. Load it
     with base="torso" and tips ["left_wam_hand", "right_wam_hand"] (14 joints). -->
<robot name="dual_wam">
  <link name="torso">
    <collision>
      <origin xyz="0.1 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.4 0.7 0.1"/></geometry>
    </collision>
  </link>
  <joint name="left_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_wam_base"/>
    <origin xyz="0.22 0.14 0.346" rpy="0 0 0"/>
  </joint>

  <!-- base mount below the shoulder housing -->
  <link name="left_wam_base">
    <collision>
      <origin xyz="0 0 -0.273" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.146"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint1" type="revolute">
    <parent link="left_wam_base"/>
    <child link="left_wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder housing (turns with joint 1) -->
  <link name="left_wam_link1">
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint2" type="revolute">
    <parent link="left_wam_link1"/>
    <child link="left_wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder pitch body -->
  <link name="left_wam_link2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint3" type="revolute">
    <parent link="left_wam_link2"/>
    <child link="left_wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="2.0"/>
  </joint>
  <!-- upper arm, 0.55 m from the shoulder to the elbow -->
  <link name="left_wam_link3">
    <collision>
      <origin xyz="0 0 0.31" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.38"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint4" type="revolute">
    <parent link="left_wam_link3"/>
    <child link="left_wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2.0"/>
  </joint>
  <!-- elbow -->
  <link name="left_wam_link4">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint5" type="revolute">
    <parent link="left_wam_link4"/>
    <child link="left_wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="30" velocity="2.0"/>
  </joint>
  <!-- forearm, 0.3 m from the elbow to the wrist -->
  <link name="left_wam_link5">
    <collision>
      <origin xyz="0 0 0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint6" type="revolute">
    <parent link="left_wam_link5"/>
    <child link="left_wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist -->
  <link name="left_wam_link6">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_joint7" type="revolute">
    <parent link="left_wam_link6"/>
    <child link="left_wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist roll and flange -->
  <link name="left_wam_link7">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_wam_hand_joint" type="fixed">
    <parent link="left_wam_link7"/>
    <child link="left_wam_hand"/>
    <origin xyz="0 0 0.1909" rpy="0 0 0"/>
  </joint>
  <!-- a simple hand: palm box on the flange and three fingers -->
  <link name="left_wam_hand">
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
  <joint name="right_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_wam_base"/>
    <origin xyz="0.22 -0.14 0.346" rpy="0 0 0"/>
  </joint>

  <!-- base mount below the shoulder housing -->
  <link name="right_wam_base">
    <collision>
      <origin xyz="0 0 -0.273" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.146"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint1" type="revolute">
    <parent link="right_wam_base"/>
    <child link="right_wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder housing (turns with joint 1) -->
  <link name="right_wam_link1">
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint2" type="revolute">
    <parent link="right_wam_link1"/>
    <child link="right_wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- shoulder pitch body -->
  <link name="right_wam_link2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint3" type="revolute">
    <parent link="right_wam_link2"/>
    <child link="right_wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="2.0"/>
  </joint>
  <!-- upper arm, 0.55 m from the shoulder to the elbow -->
  <link name="right_wam_link3">
    <collision>
      <origin xyz="0 0 0.31" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.38"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint4" type="revolute">
    <parent link="right_wam_link3"/>
    <child link="right_wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2.0"/>
  </joint>
  <!-- elbow -->
  <link name="right_wam_link4">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint5" type="revolute">
    <parent link="right_wam_link4"/>
    <child link="right_wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="30" velocity="2.0"/>
  </joint>
  <!-- forearm, 0.3 m from the elbow to the wrist -->
  <link name="right_wam_link5">
    <collision>
      <origin xyz="0 0 0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint6" type="revolute">
    <parent link="right_wam_link5"/>
    <child link="right_wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist -->
  <link name="right_wam_link6">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_joint7" type="revolute">
    <parent link="right_wam_link6"/>
    <child link="right_wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="30" velocity="2.0"/>
  </joint>
  <!-- wrist roll and flange -->
  <link name="right_wam_link7">
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_wam_hand_joint" type="fixed">
    <parent link="right_wam_link7"/>
    <child link="right_wam_hand"/>
    <origin xyz="0 0 0.1909" rpy="0 0 0"/>
  </joint>
  <!-- a simple hand: palm box on the flange and three fingers -->
  <link name="right_wam_hand">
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
