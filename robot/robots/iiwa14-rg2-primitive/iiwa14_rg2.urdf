<?xml version="1.0"?>
<!--
  KUKA LBR iiwa 14 R820 with an OnRobot RG2 gripper: neatfield's own robot description.

  Written by hand for neatfield from public facts (collected in shared/reference/robot.md); it is not
  a copy of any published URDF. Primitive geometry only (cylinders and boxes, no meshes), so it loads
  anywhere (rapier3d-urdf, urdf-rs, Foxglove) without mesh files.

  Sources of the numbers:
  - Joint origins and axes (every rpy = 0, so each link frame is parallel to the base frame at q = 0):
    lbr-stack/lbr_fri_ros2_stack, lbr_description/urdf/iiwa14/iiwa14_description.xacro (@218d723f).
    At q = 0 the joints sit at heights 0.1475, 0.360, 0.588, 0.780, 0.9875, 1.180, 1.271 m and the
    flange at 1.306 m above the mounting face.
  - Position and velocity limits: lbr-stack lbr_description/urdf/iiwa14/joint_limits.yaml (degrees,
    written here in radians), which agree with KUKA's specification for the iiwa 14 R820.
  - Effort limits (320/320/176/176/110/40/40 Nm): RobotLocomotion/drake,
    manipulation/models/iiwa_description/urdf/iiwa14_primitive_collision.urdf (lbr-stack's 200 Nm on
    every joint is a placeholder).
  - Link masses, centres of mass and inertias: lbr-stack iiwa14_description.xacro, normalised there
    to KUKA's 29.9 kg arm mass.
  - Collision cylinders: Drake's iiwa14_primitive_collision.urdf (links 0-5) moved into these link
    frames, and the bounding boxes of lbr-stack's collision meshes (links 6-7).
  - RG2: 0-110 mm opening and 40 N from the OnRobot drivers (Osaka-University-Harada-Laboratory/onrobot,
    gabrinovas/OnRobot_ROS2_Driver), 0.127 m/s finger speed from tonydle/OnRobot_ROS2_Description,
    body size from the Harada meshes. The real four-bar fingers are simplified to two prismatic
    fingers, 0-0.055 m each (q = 0 closed, opening = left + right), which the right one mimics.
    Masses: body 0.65 kg; each finger pad 0.25 kg, heavier than the real ~0.15 kg per finger because
    light pads get soft contacts in rapier and sink into what they grip (robot.md section 3.6).
  - TCP: between the finger pads, 0.200 m above the RG2 mounting face (0.235 m from the link_7 origin);
    the real RG2's TCP is at 0.218 m and its fingertips rise by up to 44 mm as the fingers close.

  Frames: iiwa_link_0 is the robot base (mounting face, z up). iiwa_link_ee is the flange. The RG2's
  z axis is the flange's z axis (approach direction); its fingers open along +y (left) and -y (right).
  No quick-changer plate is modelled between the flange and the RG2 (its thickness is not published).
-->
<robot name="iiwa14_rg2">
  <material name="iiwa_grey">
    <color rgba="0.82 0.82 0.84 1.0"/>
  </material>
  <material name="iiwa_orange">
    <color rgba="1.0 0.42 0.04 1.0"/>
  </material>
  <material name="iiwa_dark">
    <color rgba="0.25 0.25 0.27 1.0"/>
  </material>
  <material name="rg2_body">
    <color rgba="0.90 0.90 0.92 1.0"/>
  </material>
  <material name="rg2_pad">
    <color rgba="0.15 0.15 0.15 1.0"/>
  </material>

  <!-- ================================ arm ================================ -->

  <link name="iiwa_link_0">
    <inertial>
      <origin xyz="-0.012822 0 0.071507" rpy="0 0 0"/>
      <mass value="7.050378"/>
      <inertia ixx="0.031226" ixy="0" ixz="0.000871" iyy="0.039697" iyz="0" izz="0.043102"/>
    </inertial>
    <visual>
      <origin xyz="-0.015 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.139" length="0.17"/></geometry>
      <material name="iiwa_dark"/>
    </visual>
    <collision>
      <origin xyz="-0.015 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.139" length="0.17"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1475" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 85 deg/s -->
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.4835298641951802" effort="320"/>
  </joint>

  <link name="iiwa_link_1">
    <inertial>
      <origin xyz="0 -0.033795 0.132404" rpy="0 0 0"/>
      <mass value="5.289529"/>
      <inertia ixx="0.042462" ixy="0" ixz="0" iyy="0.042838" iyz="0.006341" izz="0.01587"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.014 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.101" length="0.29"/></geometry>
      <material name="iiwa_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.014 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.101" length="0.29"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 -0.01 0.2125" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-120 deg, 85 deg/s -->
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="1.4835298641951802" effort="320"/>
  </joint>

  <link name="iiwa_link_2">
    <inertial>
      <origin xyz="0.000136 0.047548 0.076322" rpy="0 0 0"/>
      <mass value="5.688888"/>
      <inertia ixx="0.055182" ixy="-0.000033" ixz="0.000056" iyy="0.053983" iyz="0.010034" izz="0.016523"/>
    </inertial>
    <visual>
      <origin xyz="0 0.045 0.056" rpy="0 0 0"/>
      <geometry><cylinder radius="0.101" length="0.29"/></geometry>
      <material name="iiwa_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.045 0.056" rpy="0 0 0"/>
      <geometry><cylinder radius="0.101" length="0.29"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.01 0.228" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 100 deg/s -->
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.7453292519943295" effort="176"/>
  </joint>

  <link name="iiwa_link_3">
    <inertial>
      <origin xyz="0 0.034913 0.123108" rpy="0 0 0"/>
      <mass value="3.461245"/>
      <inertia ixx="0.02172" ixy="0" ixz="0" iyy="0.02073" iyz="-0.003845" izz="0.007701"/>
    </inertial>
    <visual>
      <origin xyz="0 0.025 0.1135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.092" length="0.29"/></geometry>
      <material name="iiwa_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.025 0.1135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.092" length="0.29"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0.0105 0.192" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <!-- +-120 deg, 75 deg/s -->
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="1.3089969389957472" effort="176"/>
  </joint>

  <link name="iiwa_link_4">
    <inertial>
      <origin xyz="0 -0.039793 0.086944" rpy="0 0 0"/>
      <mass value="4.122995"/>
      <inertia ixx="0.03241" ixy="0" ixz="0" iyy="0.030758" iyz="-0.006022" izz="0.009883"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0355 0.056" rpy="0 0 0"/>
      <geometry><cylinder radius="0.092" length="0.25"/></geometry>
      <material name="iiwa_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.0355 0.056" rpy="0 0 0"/>
      <geometry><cylinder radius="0.092" length="0.25"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 -0.0105 0.2075" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 130 deg/s -->
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="2.2689280275926285" effort="110"/>
  </joint>

  <link name="iiwa_link_5">
    <inertial>
      <origin xyz="0 -0.029824 0.076267" rpy="0 0 0"/>
      <mass value="1.563756"/>
      <inertia ixx="0.008677" ixy="0" ixz="0" iyy="0.007297" iyz="0.002869" izz="0.003935"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.03 0.107" rpy="0.3 0 0"/>
      <geometry><cylinder radius="0.07" length="0.29"/></geometry>
      <material name="iiwa_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.03 0.107" rpy="0.3 0 0"/>
      <geometry><cylinder radius="0.07" length="0.29"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 -0.0707 0.1925" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-120 deg, 135 deg/s -->
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="2.356194490192345" effort="40"/>
  </joint>

  <link name="iiwa_link_6">
    <inertial>
      <origin xyz="0 0.07102 0.00495" rpy="0 0 0"/>
      <mass value="2.457878"/>
      <inertia ixx="0.007227" ixy="0" ixz="0" iyy="0.006958" iyz="0.000318" izz="0.004734"/>
    </inertial>
    <visual>
      <origin xyz="0 0.0707 -0.003" rpy="0 0 0"/>
      <geometry><cylinder radius="0.068" length="0.167"/></geometry>
      <material name="iiwa_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0.0707 -0.003" rpy="0 0 0"/>
      <geometry><cylinder radius="0.068" length="0.167"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.0707 0.091" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-175 deg, 135 deg/s -->
    <limit lower="-3.0543261909900767" upper="3.0543261909900767" velocity="2.356194490192345" effort="40"/>
  </joint>

  <link name="iiwa_link_7">
    <inertial>
      <origin xyz="0.000003 -0.000002 0.013782" rpy="0 0 0"/>
      <mass value="0.265331"/>
      <inertia ixx="0.000175" ixy="0" ixz="0" iyy="0.000175" iyz="0" izz="0.000306"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.055"/></geometry>
      <material name="iiwa_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.055"/></geometry>
    </collision>
  </link>

  <!-- The flange (media flange face), 1.306 m above the base at q = 0. -->
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>

  <link name="iiwa_link_ee"/>

  <!-- ================================ RG2 ================================ -->

  <joint name="rg2_mount_joint" type="fixed">
    <parent link="iiwa_link_ee"/>
    <child link="rg2_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="rg2_base">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.65"/>
      <inertia ixx="0.0014993" ixy="0" ixz="0" iyy="0.0014912" iyz="0" izz="0.00061755"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.074" rpy="0 0 0"/>
      <geometry><box size="0.075 0.076 0.148"/></geometry>
      <material name="rg2_body"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.074" rpy="0 0 0"/>
      <geometry><box size="0.075 0.076 0.148"/></geometry>
    </collision>
  </link>

  <!-- The fingers' joint origins are the inner faces of the pads at the grasp height; q is how far
       each face has moved out from the centre, so the opening is q_left + q_right (0-110 mm). -->
  <joint name="rg2_finger_left_joint" type="prismatic">
    <parent link="rg2_base"/>
    <child link="rg2_finger_left"/>
    <origin xyz="0 0 0.200" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.055" velocity="0.127" effort="40"/>
  </joint>

  <link name="rg2_finger_left">
    <inertial>
      <origin xyz="0 0.006 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.000036333" ixy="0" ixz="0" iyy="0.000041667" iyz="0" izz="0.000011333"/>
    </inertial>
    <visual>
      <origin xyz="0 0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.020 0.012 0.040"/></geometry>
      <material name="rg2_pad"/>
    </visual>
    <collision>
      <origin xyz="0 0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.020 0.012 0.040"/></geometry>
    </collision>
  </link>

  <joint name="rg2_finger_right_joint" type="prismatic">
    <parent link="rg2_base"/>
    <child link="rg2_finger_right"/>
    <origin xyz="0 0 0.200" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.055" velocity="0.127" effort="40"/>
    <!-- rapier3d-urdf ignores mimic; the simulation couples the fingers itself. -->
    <mimic joint="rg2_finger_left_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="rg2_finger_right">
    <inertial>
      <origin xyz="0 -0.006 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.000036333" ixy="0" ixz="0" iyy="0.000041667" iyz="0" izz="0.000011333"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.020 0.012 0.040"/></geometry>
      <material name="rg2_pad"/>
    </visual>
    <collision>
      <origin xyz="0 -0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.020 0.012 0.040"/></geometry>
    </collision>
  </link>

  <!-- Tool centre point: midway between the pads, z along the approach direction. -->
  <joint name="tcp_joint" type="fixed">
    <parent link="rg2_base"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.200" rpy="0 0 0"/>
  </joint>

  <link name="tcp"/>
</robot>
