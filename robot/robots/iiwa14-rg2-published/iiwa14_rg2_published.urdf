<?xml version="1.0" ?>
<!--
  KUKA LBR iiwa 14 R820 with an OnRobot RG2, assembled from two published descriptions (see README.md
  beside this file for repositories, commits and licences). Plain URDF: no xacro, no ROS needed; the
  package:// URIs resolve through the robot profile iiwa14-rg2-published.toml.

  - Arm: Drake's iiwa14_mesh_collision.urdf (RobotLocomotion/models, iiwa_description) as written,
    from its <robot> element to its last <transmission>: OBJ collision meshes, glTF visual meshes.
  - Mount: a fixed joint from Drake's iiwa_link_ee_kuka (KUKA's flange frame: 0.045 m above the
    link 7 origin, axes parallel to link 7, z out of the flange; 1.306 m above iiwa_link_0 at q = 0)
    to the RG2's base link, with zero offset: the RG2 base mesh's mounting face is its z = 0 plane,
    and, as in neatfield's primitive model, no quick-changer or adapter plate is modelled. The RG2's
    fingers open along the flange's y axis, as in the primitive model.
  - Gripper: Osaka's onrobot_rg2_expanded.urdf (the xacro expanded with PyPI xacrodoc) as written,
    except: its `world` link and `joint0` (which fix the gripper to the world for display) are left
    out, replaced by the mount; and its placeholder inertials (0.7 kg base, 0.05 kg and 1e-3 kg m^2 for
    every finger link) are replaced by OnRobot's own masses (onrobot-ros2, onrobot_rg2.urdf), each
    link's centre of mass and inertia being its collision mesh at uniform density (OnRobot's link
    frames differ from Osaka's, so their inertia tensors cannot be copied).
  - TCP: `tcp`, midway between the finger pads at finger_joint = 0 (76 mm opening): 0.2019 m along the
    RG2's z axis from its mounting face (see the tcp joint).
-->
<!-- ===================================================================== -->
<!-- Collision models: complex meshes can drastically affect run time.
     Therefore most collision models are omitted in this model and link 7 uses a
     polytope model.
-->
<!-- ===================================================================== -->
<robot name="iiwa14_rg2_published" xmlns:drake="http://drake.mit.edu">
  <!-- Import Rviz colors -->
  <material name="Black">
    <color rgba="0.0 0.0 0.0 1.0"/>
  </material>
  <material name="Blue">
    <color rgba="0.0 0.0 0.8 1.0"/>
  </material>
  <material name="Green">
    <color rgba="0.0 0.8 0.0 1.0"/>
  </material>
  <material name="Grey">
    <color rgba="0.4 0.4 0.4 1.0"/>
  </material>
  <material name="Orange">
    <color rgba="1.0 0.4235294117647059 0.0392156862745098 1.0"/>
  </material>
  <material name="Brown">
    <color rgba="0.8705882352941177 0.8117647058823529 0.7647058823529411 1.0"/>
  </material>
  <material name="Red">
    <color rgba="0.8 0.0 0.0 1.0"/>
  </material>
  <material name="White">
    <color rgba="1.0 1.0 1.0 1.0"/>
  </material>
  <!-- Provide additional material for the silver logo band. -->
  <material name="Silver">
    <color rgba="0.6 0.6 0.6 1.0"/>
  </material>
  <!-- Defines a base link that will serve as the model's root. -->
  <link name="base"/>
  <!--joint between {parent} and link_0-->
  <joint name="iiwa_base_joint" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="base"/>
    <child link="iiwa_link_0"/>
  </joint>
  <link name="iiwa_link_0">
    <inertial>
      <origin rpy="0 0 0" xyz="-0.1 0 0.07"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_0.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_0.obj"/>
      </geometry>
      <material name="Grey"/>
    </collision>
    <self_collision_checking>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <capsule length="0.25" radius="0.15"/>
      </geometry>
    </self_collision_checking>
  </link>
  <!-- joint between link_0 and link_1 -->
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin rpy="0 0 0" xyz="0 0 0.1575"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.57" effort="320" lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.4835298641951802"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.9321531433504737" soft_upper_limit="2.9321531433504737"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0001321</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 -0.03 0.12"/>
      <mass value="5.76"/>
      <inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_1.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_1.obj"/>
      </geometry>
      <material name="Grey"/>
    </collision>
  </link>
  <!-- joint between link_1 and link_2 -->
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin rpy="1.5707963267948966   0 3.141592653589793" xyz="0 0 0.2025"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.57" effort="320" lower="-2.0943951023931953" upper="2.0943951023931953" velocity="1.4835298641951802"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.0594885173533086" soft_upper_limit="2.0594885173533086"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0001321</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_2">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0003 0.059 0.042"/>
      <mass value="6.35"/>
      <!-- 3.95 kuka CAD value-->
      <!--4 Original Drake URDF value-->
      <inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.0304"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_2_orange.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_2_grey.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_2.obj"/>
      </geometry>
      <material name="Orange"/>
    </collision>
  </link>
  <!-- joint between link_2 and link_3 -->
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin rpy="1.5707963267948966 0 3.141592653589793" xyz="0 0.2045 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="8.74" effort="176" lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.7453292519943295"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.0594885173533086" soft_upper_limit="2.0594885173533086"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0001321</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0.03 0.13"/>
      <mass value="3.5"/>
      <!--3.18 kuka CAD value-->
      <!--3 Original Drake URDF value-->
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_3.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/kuka.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/band.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_3.obj"/>
      </geometry>
      <material name="Grey"/>
    </collision>
  </link>
  <!-- joint between link_3 and link_4 -->
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0.2155"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="11.36" effort="176" lower="-2.0943951023931953" upper="2.0943951023931953" velocity="1.3089969389957472"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.0594885173533086" soft_upper_limit="2.0594885173533086"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0001321</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_4">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0.067 0.034"/>
      <mass value="3.5"/>
      <!--2.74 kuka CAD value-->
      <!--2.7 Original Drake URDF value-->
      <inertia ixx="0.017" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.0164"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_4_orange.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_4_grey.gltf"/>
      </geometry>
      <material name="Grey"/>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_4.obj"/>
      </geometry>
      <material name="Orange"/>
    </collision>
  </link>
  <!-- joint between link_4 and link_5 -->
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin rpy="-1.5707963267948966 3.141592653589793 0" xyz="0 0.1845 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="12.23" effort="110" lower="-2.9670597283903604" upper="2.9670597283903604" velocity="2.2689280275926285"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.0594885173533086" soft_upper_limit="2.0594885173533086"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="100.0"/>
    <drake:rotor_inertia>0.0001321</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_5">
    <inertial>
      <origin rpy="0 0 0" xyz="0.0001 0.021 0.076"/>
      <mass value="3.5"/>
      <!--1.69 kuka CAD value-->
      <!--1.7 Original Drake URDF value-->
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_5.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/kuka.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/band.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_5.obj"/>
      </geometry>
      <material name="Grey"/>
    </collision>
  </link>
  <!-- joint between link_5 and link_6 -->
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin rpy="1.5707963267948966 0 0" xyz="0 0 0.2155"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="15.72" effort="40" lower="-2.0943951023931953" upper="2.0943951023931953" velocity="2.356194490192345"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-2.0594885173533086" soft_upper_limit="2.0594885173533086"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0000454</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_6">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0.0006 0.0004"/>
      <mass value="1.8"/>
      <!--1.8 kuka CAD value-->
      <!--1.8 Original Drake URDF value-->
      <inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_6_grey.gltf"/>
      </geometry>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_6_orange.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_6.obj"/>
      </geometry>
      <material name="Orange"/>
    </collision>
  </link>
  <!-- joint between link_6 and link_7 -->
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin rpy="-1.5707963267948966 3.141592653589793 0" xyz="0 0.081 0"/>
    <axis xyz="0 0 1"/>
    <limit drake:acceleration="15.72" effort="40" lower="-3.0543261909900763" upper="3.0543261909900763" velocity="2.356194490192345"/>
    <safety_controller k_position="100" k_velocity="2" soft_lower_limit="-3.01941960595019" soft_upper_limit="3.01941960595019"/>
    <dynamics damping="0.5"/>
    <drake:gear_ratio value="160.0"/>
    <drake:rotor_inertia>0.0000454</drake:rotor_inertia>
  </joint>
  <link name="iiwa_link_7">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.02"/>
      <mass value="1.2"/>
      <!--0.31 kuka CAD value-->
      <!--0.3 Original Drake URDF value-->
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/visual/link_7.gltf"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://drake_models/iiwa_description/meshes/iiwa14/collision/link_7.obj"/>
      </geometry>
      <material name="Grey"/>
    </collision>
  </link>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee_kuka"/>
    <origin rpy="3.141592653589793 3.141592653589793 3.141592653589793" xyz="0 0 0.045"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="iiwa_link_ee_kuka">
    </link>
  <joint name="iiwa_tool0_joint" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin rpy="0 -1.570796326794897 0" xyz="0 0 0.045"/>
  </joint>
  <link name="iiwa_link_ee">
    </link>
  <frame link="iiwa_link_ee" name="iiwa_frame_ee" rpy="3.141592653589793 0 1.570796326794897" xyz="0.09 0 0"/>
  <drake:collision_filter_group name="iiwa_wrist">
    <drake:member link="iiwa_link_5"/>
    <drake:member link="iiwa_link_6"/>
    <drake:member link="iiwa_link_7"/>
    <drake:ignored_collision_filter_group name="iiwa_wrist"/>
  </drake:collision_filter_group>
  <!-- Load Gazebo lib and set the robot namespace -->
  <gazebo>
    <plugin filename="libgazebo_ros_control.so" name="gazebo_ros_controller">
      <robotNamespace>/iiwa</robotNamespace>
    </plugin>
  </gazebo>
  <!-- Link0 -->
  <gazebo reference="iiwa_link_0">
    <material>Gazebo/Grey</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link1 -->
  <gazebo reference="iiwa_link_1">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link2 -->
  <gazebo reference="iiwa_link_2">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link3 -->
  <gazebo reference="iiwa_link_3">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link4 -->
  <gazebo reference="iiwa_link_4">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link5 -->
  <gazebo reference="iiwa_link_5">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link6 -->
  <gazebo reference="iiwa_link_6">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <!-- Link7 -->
  <gazebo reference="iiwa_link_7">
    <material>Gazebo/Grey</material>
    <mu1>0.2</mu1>
    <mu2>0.2</mu2>
  </gazebo>
  <transmission name="iiwa_tran_1">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_1">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_1">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_2">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_2">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_2">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_3">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_3">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_3">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_4">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_4">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_4">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_5">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_5">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_5">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_6">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_6">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_6">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="iiwa_tran_7">
    <robotNamespace>/iiwa</robotNamespace>
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="iiwa_joint_7">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="iiwa_motor_7">
      <hardwareInterface>PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <!-- ======== Mount: the RG2 on the flange (iiwa_link_ee_kuka), no adapter plate ======== -->
  <joint name="rg2_mount_joint" type="fixed">
    <parent link="iiwa_link_ee_kuka"/>
    <child link="onrobot_rg2_base_link"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
  </joint>

  <!-- ======== OnRobot RG2: Osaka-University-Harada-Laboratory/onrobot, onrobot_rg2_expanded.urdf ======== -->
  <link name="onrobot_rg2_base_link">
    <!-- Mass: vendor base_link 0.193452 + body_link 0.463837 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00002 0.00024 0.06413"/>
      <mass value="0.657289"/>
      <inertia ixx="1.2715e-03" ixy="-2.4698e-07" ixz="4.8157e-06" iyy="1.2012e-03" iyz="-1.0749e-06" izz="3.9709e-04"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/base_link.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.8 0.8 0.8 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/base_link.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="onrobot_rg2_base_link">
    <mu1>1.0</mu1>
    <mu2>1.0</mu2>
    <selfCollide>false</selfCollide>
    <material>Gazebo/White</material>
  </gazebo>
  <link name="left_outer_knuckle">
    <!-- Mass: vendor outer_proximal_finger_link 0.000950 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00039 -0.01464 0.01325"/>
      <mass value="0.000950"/>
      <inertia ixx="3.5444e-07" ixy="-1.5164e-11" ixz="-6.8746e-12" iyy="2.1249e-07" iyz="1.4105e-07" izz="2.0410e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/outer_knuckle.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.8 0.8 0.8 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/outer_knuckle.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_outer_knuckle">
    <mu1>0.1</mu1>
    <mu2>0.1</mu2>
    <selfCollide>false</selfCollide>
    <material>Gazebo/White</material>
  </gazebo>
  <link name="left_inner_knuckle">
    <!-- Mass: vendor inner_proximal_finger_link 0.011053 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00039 -0.01803 0.01778"/>
      <mass value="0.011053"/>
      <inertia ixx="3.5330e-06" ixy="2.6877e-10" ixz="1.7936e-10" iyy="2.3270e-06" iyz="1.6761e-06" izz="2.4292e-06"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/inner_knuckle.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.8 0.8 0.8 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/inner_knuckle.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_inner_knuckle">
    <mu1>0.1</mu1>
    <mu2>0.1</mu2>
    <selfCollide>false</selfCollide>
    <material>Gazebo/White</material>
  </gazebo>
  <link name="left_inner_finger">
    <!-- Mass: vendor finger_base_link 0.011344 + finger_tip_link 0.004351 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00040 0.00877 0.02401"/>
      <mass value="0.015695"/>
      <inertia ixx="3.7506e-06" ixy="1.9218e-10" ixz="-1.3564e-09" iyy="3.6833e-06" iyz="-8.7925e-07" izz="9.7387e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/inner_finger.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.1 0.1 0.1 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/inner_finger.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="left_inner_finger">
    <kp>1000000.0</kp>
    <kd>1.0</kd>
    <kd>1.0</kd>
    <mu1>1.0</mu1>
    <mu2>1.0</mu2>
    <minDepth>0.00001</minDepth>
    <selfCollide>false</selfCollide>
    <material>Gazebo/Black</material>
  </gazebo>
  <link name="right_outer_knuckle">
    <!-- Mass: vendor outer_proximal_finger_link 0.000950 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00039 -0.01464 0.01325"/>
      <mass value="0.000950"/>
      <inertia ixx="3.5444e-07" ixy="-1.5164e-11" ixz="-6.8746e-12" iyy="2.1249e-07" iyz="1.4105e-07" izz="2.0410e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/outer_knuckle.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.8 0.8 0.8 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/outer_knuckle.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_outer_knuckle">
    <mu1>0.1</mu1>
    <mu2>0.1</mu2>
    <selfCollide>false</selfCollide>
    <material>Gazebo/White</material>
  </gazebo>
  <link name="right_inner_knuckle">
    <!-- Mass: vendor inner_proximal_finger_link 0.011053 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00039 -0.01803 0.01778"/>
      <mass value="0.011053"/>
      <inertia ixx="3.5330e-06" ixy="2.6877e-10" ixz="1.7936e-10" iyy="2.3270e-06" iyz="1.6761e-06" izz="2.4292e-06"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/inner_knuckle.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.8 0.8 0.8 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/inner_knuckle.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_inner_knuckle">
    <mu1>0.1</mu1>
    <mu2>0.1</mu2>
    <selfCollide>false</selfCollide>
    <material>Gazebo/White</material>
  </gazebo>
  <link name="right_inner_finger">
    <!-- Mass: vendor finger_base_link 0.011344 + finger_tip_link 0.004351 kg (OnRobot). Centre of mass and inertia: the collision mesh at uniform density. -->
    <inertial>
      <origin rpy="0 0 0" xyz="-0.00040 0.00877 0.02401"/>
      <mass value="0.015695"/>
      <inertia ixx="3.7506e-06" ixy="1.9218e-10" ixz="-1.3564e-09" iyy="3.6833e-06" iyz="-8.7925e-07" izz="9.7387e-07"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/visual/inner_finger.stl"/>
      </geometry>
      <material name="">
        <color rgba="0.1 0.1 0.1 1"/>
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="package://onrobot_rg_description/meshes/rg2/collision/inner_finger.stl"/>
      </geometry>
    </collision>
  </link>
  <gazebo reference="right_inner_finger">
    <kp>1000000.0</kp>
    <kd>1.0</kd>
    <kd>1.0</kd>
    <mu1>1.0</mu1>
    <mu2>1.0</mu2>
    <minDepth>0.00001</minDepth>
    <selfCollide>false</selfCollide>
    <material>Gazebo/Black</material>
  </gazebo>
  <joint name="finger_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.017178 0.125797"/>
    <parent link="onrobot_rg2_base_link"/>
    <child link="left_outer_knuckle"/>
    <axis xyz="-1 0 0"/>
    <limit effort="1000" lower="-0.558505" upper="0.785398" velocity="100.0"/>
  </joint>
  <joint name="left_inner_knuckle_joint" type="revolute">
    <origin rpy="0 0 0.0" xyz="0 -0.007678 0.1422970"/>
    <parent link="onrobot_rg2_base_link"/>
    <child link="left_inner_knuckle"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-0.785398" upper="0.785398" velocity="100.0"/>
    <mimic joint="finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="left_inner_finger_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.039592 0.038177000000000016"/>
    <parent link="left_outer_knuckle"/>
    <child link="left_inner_finger"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-0.872665" upper="0.872665" velocity="100.0"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="right_outer_knuckle_joint" type="revolute">
    <origin rpy="0 0 3.141592653589793" xyz="0 0.017178 0.125797"/>
    <parent link="onrobot_rg2_base_link"/>
    <child link="right_outer_knuckle"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-0.785398" upper="0.785398" velocity="100.0"/>
    <mimic joint="finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="right_inner_knuckle_joint" type="revolute">
    <origin rpy="0 0 -3.141592653589793" xyz="0 0.007678 0.1422970"/>
    <parent link="onrobot_rg2_base_link"/>
    <child link="right_inner_knuckle"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-0.785398" upper="0.785398" velocity="100.0"/>
    <mimic joint="finger_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="right_inner_finger_joint" type="revolute">
    <origin rpy="0 0 0" xyz="0 -0.039592 0.038177000000000016"/>
    <parent link="right_outer_knuckle"/>
    <child link="right_inner_finger"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" lower="-0.872665" upper="0.872665" velocity="100.0"/>
    <mimic joint="finger_joint" multiplier="1" offset="0"/>
  </joint>
  <transmission name="finger_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="finger_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="finger_joint_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <gazebo>
    <plugin filename="libgazebo_ros_control.so" name="gazebo_ros_control">
      <robotNamespace>/onrobot_rg2</robotNamespace>
      <robotSimType>gazebo_ros_control/DefaultRobotHWSim</robotSimType>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="libroboticsgroup_upatras_gazebo_mimic_joint_plugin.so" name="mimic_left_inner_knuckle_joint">
      <joint>finger_joint</joint>
      <mimicJoint>left_inner_knuckle_joint</mimicJoint>
      <multiplier>-1.0</multiplier>
      <offset>0.0</offset>
      <maxEffort>5.0</maxEffort>
      <!-- <hasPID /> -->
    </plugin>
    <plugin filename="libroboticsgroup_upatras_gazebo_mimic_joint_plugin.so" name="mimic_right_inner_knuckle_joint">
      <joint>finger_joint</joint>
      <mimicJoint>right_inner_knuckle_joint</mimicJoint>
      <multiplier>-1.0</multiplier>
      <offset>0.0</offset>
      <maxEffort>5.0</maxEffort>
      <!-- <hasPID /> -->
    </plugin>
    <plugin filename="libroboticsgroup_upatras_gazebo_mimic_joint_plugin.so" name="mimic_left_inner_finger_joint">
      <joint>finger_joint</joint>
      <mimicJoint>left_inner_finger_joint</mimicJoint>
      <multiplier>1.0</multiplier>
      <offset>0.0</offset>
      <maxEffort>5.0</maxEffort>
      <!-- <hasPID /> -->
    </plugin>
    <plugin filename="libroboticsgroup_upatras_gazebo_mimic_joint_plugin.so" name="mimic_right_inner_finger_joint">
      <joint>finger_joint</joint>
      <mimicJoint>right_inner_finger_joint</mimicJoint>
      <multiplier>1.0</multiplier>
      <offset>0.0</offset>
      <maxEffort>5.0</maxEffort>
      <!-- <hasPID /> -->
    </plugin>
    <plugin filename="libroboticsgroup_upatras_gazebo_mimic_joint_plugin.so" name="mimic_right_outer_knuckle_joint">
      <joint>finger_joint</joint>
      <mimicJoint>right_outer_knuckle_joint</mimicJoint>
      <multiplier>-1.0</multiplier>
      <offset>0.0</offset>
      <maxEffort>5.0</maxEffort>
      <!-- <hasPID /> -->
    </plugin>
  </gazebo>

  <!-- Tool centre point, midway between the finger pads at finger_joint = 0. Each inner finger's
       origin is at z = 0.125797 + 0.038177 = 0.163974 m (finger_joint origin plus
       inner_finger_joint origin; the fingers stay parallel, inner_finger_joint mimicking +1 against
       finger_joint's -x axis), at y = -+0.056770 m. Each pad (the inner_finger mesh's face at
       y = 0.01895 m, facing the other finger) spans z 0.0230 .. 0.0528 m of the finger frame, so its
       centre is at 0.163974 + 0.037877 = 0.2019 m; by symmetry it is midway at y = 0 (the pad's x
       centre, -0.0004 m, is mesh rounding and left out). Over finger_joint's range the pads' centre
       moves from z = 0.1751 m (open, 104 mm) to 0.2187 m (closed). -->
  <joint name="tcp_joint" type="fixed">
    <parent link="onrobot_rg2_base_link"/>
    <child link="tcp"/>
    <origin rpy="0 0 0" xyz="0 0 0.2019"/>
  </joint>
  <link name="tcp"/>
</robot>
