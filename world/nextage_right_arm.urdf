<?xml version="1.0"?>
<!-- NEXTAGE right arm with primitive geometry. Joint origins, axes and limits are the public
     NextageOpen URDF's (see README "The world"); links are cylinders and boxes sized to them.
     The chest and head joints are fixed: the tasks move only the six right-arm joints.
     RARM_TOOL is the grip frame: tool x along the hand's pointing direction, tool z up when the
     hand holds the tool level. -->
<robot name="nextage_right_arm">
  <material name="white"><color rgba="0.93 0.93 0.90 1"/></material>
  <material name="grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="dark"><color rgba="0.30 0.31 0.33 1"/></material>

  <link name="WAIST">
    <visual><origin xyz="0 0 -0.10" rpy="0 0 0"/><geometry><box size="0.20 0.30 0.20"/></geometry><material name="white"/></visual>
  </link>
  <joint name="CHEST_JOINT0" type="fixed">
    <parent link="WAIST"/><child link="CHEST_JOINT0_Link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="CHEST_JOINT0_Link">
    <visual><origin xyz="-0.02 0 0.25" rpy="0 0 0"/><geometry><box size="0.20 0.26 0.30"/></geometry><material name="white"/></visual>
  </link>
  <joint name="HEAD_JOINT0" type="fixed">
    <parent link="CHEST_JOINT0_Link"/><child link="HEAD_JOINT0_Link"/>
    <origin xyz="0 0 0.5695" rpy="0 0 0"/>
  </joint>
  <link name="HEAD_JOINT0_Link"/>
  <joint name="HEAD_JOINT1" type="fixed">
    <parent link="HEAD_JOINT0_Link"/><child link="HEAD_JOINT1_Link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="HEAD_JOINT1_Link">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><box size="0.14 0.16 0.12"/></geometry><material name="white"/></visual>
  </link>

  <joint name="RARM_JOINT0" type="revolute">
    <parent link="CHEST_JOINT0_Link"/><child link="RARM_JOINT0_Link"/>
    <origin xyz="0 -0.145 0.370296" rpy="0.261799 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1.53589" upper="1.53589" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT0_Link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.10"/></geometry><material name="white"/></visual>
  </link>
  <joint name="RARM_JOINT1" type="revolute">
    <parent link="RARM_JOINT0_Link"/><child link="RARM_JOINT1_Link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.44346" upper="1.0472" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT1_Link">
    <!-- upper arm: from the shoulder to the elbow at (0, -0.095, -0.25) -->
    <visual><origin xyz="0 -0.0475 -0.125" rpy="0.3634 0 0"/><geometry><cylinder radius="0.045" length="0.267"/></geometry><material name="white"/></visual>
  </link>
  <joint name="RARM_JOINT2" type="revolute">
    <parent link="RARM_JOINT1_Link"/><child link="RARM_JOINT2_Link"/>
    <origin xyz="0 -0.095 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.75762" upper="0" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT2_Link">
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="RARM_JOINT3" type="revolute">
    <parent link="RARM_JOINT2_Link"/><child link="RARM_JOINT3_Link"/>
    <origin xyz="-0.03 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.87979" upper="1.8326" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT3_Link">
    <!-- forearm: from the elbow roll to the wrist at (0, 0, -0.235) -->
    <visual><origin xyz="0 0 -0.1175" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.235"/></geometry><material name="white"/></visual>
  </link>
  <joint name="RARM_JOINT4" type="revolute">
    <parent link="RARM_JOINT3_Link"/><child link="RARM_JOINT4_Link"/>
    <origin xyz="0 0 -0.235" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-1.74533" upper="1.74533" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT4_Link">
    <visual><origin xyz="-0.0235 0 -0.045" rpy="0 0 0"/><geometry><box size="0.07 0.07 0.10"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="RARM_JOINT5" type="revolute">
    <parent link="RARM_JOINT4_Link"/><child link="RARM_JOINT5_Link"/>
    <origin xyz="-0.047 0 -0.09" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-2.84489" upper="2.84489" effort="100" velocity="0.5"/>
  </joint>
  <link name="RARM_JOINT5_Link">
    <!-- hand -->
    <visual><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><box size="0.06 0.09 0.10"/></geometry><material name="dark"/></visual>
  </link>
  <joint name="RARM_TOOL" type="fixed">
    <parent link="RARM_JOINT5_Link"/><child link="RARM_TOOL_Link"/>
    <origin xyz="0 0 -0.08" rpy="0 1.5708 0"/>
  </joint>
  <link name="RARM_TOOL_Link"/>
</robot>
