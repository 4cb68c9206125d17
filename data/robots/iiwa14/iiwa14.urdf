<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820, primitive collision geometry, a suction cup on the flange and a wrist camera.
     Joint origins as Drake's iiwa14 description (= pybullet_data kuka_iiwa), limits from KUKA's data sheet,
     masses and inertias from Drake's iiwa14_primitive_collision.urdf; see README.md beside this file. -->
<robot name="iiwa14">
  <material name="grey"><color rgba="0.4 0.4 0.4 1"/></material>
  <material name="orange"><color rgba="1.0 0.42 0.04 1"/></material>
  <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
  <link name="iiwa_link_0">
    <inertial><origin xyz="-0.1 0 0.07" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/></inertial>
    <visual><origin xyz="-0.015 0 0.0775" rpy="0 0 0"/><geometry><cylinder radius="0.139" length="0.155"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.015 0 0.0775" rpy="0 0 0"/><geometry><cylinder radius="0.139" length="0.155"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705973" upper="2.96705973" velocity="1.48352986" effort="320"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_1">
    <inertial><origin xyz="0 -0.03 0.12" rpy="0 0 0"/><mass value="5.76"/><inertia ixx="0.033" ixy="0" ixz="0" iyy="0.0333" iyz="0" izz="0.0123"/></inertial>
    <visual><origin xyz="0 -0.014 0.14" rpy="0 0 0"/><geometry><cylinder radius="0.101" length="0.29"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 -0.014 0.14" rpy="0 0 0"/><geometry><cylinder radius="0.101" length="0.29"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="1.48352986" effort="320"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_2">
    <inertial><origin xyz="0.0003 0.059 0.042" rpy="0 0 0"/><mass value="6.35"/><inertia ixx="0.0305" ixy="0" ixz="0" iyy="0.0304" iyz="0" izz="0.011"/></inertial>
    <visual><origin xyz="0 0.056 0.035" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.101" length="0.29"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0.056 0.035" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.101" length="0.29"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.57079633 0 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705973" upper="2.96705973" velocity="1.74532925" effort="176"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_3">
    <inertial><origin xyz="0 0.03 0.13" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.025" ixy="0" ixz="0" iyy="0.0238" iyz="0" izz="0.0076"/></inertial>
    <visual><origin xyz="0 0.025 0.137" rpy="0 0 0"/><geometry><cylinder radius="0.092" length="0.29"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.025 0.137" rpy="0 0 0"/><geometry><cylinder radius="0.092" length="0.29"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="1.30899694" effort="176"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_4">
    <inertial><origin xyz="0 0.067 0.034" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.017" ixy="0" ixz="0" iyy="0.0164" iyz="0" izz="0.006"/></inertial>
    <visual><origin xyz="0 0.056 0.025" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.092" length="0.25"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0.056 0.025" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.092" length="0.25"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.57079633 3.14159265 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705973" upper="2.96705973" velocity="2.26892803" effort="110"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_5">
    <inertial><origin xyz="0.0001 0.021 0.076" rpy="0 0 0"/><mass value="3.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.0087" iyz="0" izz="0.00449"/></inertial>
    <visual><origin xyz="0 0.024 0.11" rpy="-0.3 0 0"/><geometry><cylinder radius="0.065" length="0.25"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.024 0.11" rpy="-0.3 0 0"/><geometry><cylinder radius="0.065" length="0.25"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" velocity="2.35619449" effort="40"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_6">
    <inertial><origin xyz="0 0.0006 0.0004" rpy="0 0 0"/><mass value="1.8"/><inertia ixx="0.0049" ixy="0" ixz="0" iyy="0.0047" iyz="0" izz="0.0036"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.13"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.13"/></geometry></collision>
    <visual><origin xyz="0 0.035 0" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.06" length="0.07"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0.035 0" rpy="1.57079633 0 0"/><geometry><cylinder radius="0.06" length="0.07"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.57079633 3.14159265 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05432619" upper="3.05432619" velocity="2.35619449" effort="40"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <link name="iiwa_link_7">
    <inertial><origin xyz="0 0 0.02" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><origin xyz="0 0 0.0215" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.043"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.0215" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.043"/></geometry></collision>
  </link>
  <joint name="iiwa_flange_joint" type="fixed">
    <parent link="iiwa_link_7"/><child link="iiwa_flange"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <!-- the media flange's face (Drake's iiwa_link_ee_kuka): z out of the flange, on A7's axis -->
  <link name="iiwa_flange">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="suction_stem_mount" type="fixed">
    <parent link="iiwa_flange"/><child link="suction_stem"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- vacuum adapter: a 40 mm x 60 mm cylinder on the flange -->
  <link name="suction_stem">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.1"/><inertia ixx="4e-05" ixy="0" ixz="0" iyy="4e-05" iyz="0" izz="2e-05"/></inertial>
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.06"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.06"/></geometry></collision>
  </link>
  <joint name="suction_cup_mount" type="fixed">
    <parent link="suction_stem"/><child link="suction_cup"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <!-- the cup: 18 mm diameter, 12 mm tall; its contacts with an object are the seal's -->
  <link name="suction_cup">
    <inertial><origin xyz="0 0 0.006" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="3.225e-07" ixy="0" ixz="0" iyy="3.225e-07" iyz="0" izz="4.05e-07"/></inertial>
    <visual><origin xyz="0 0 0.006" rpy="0 0 0"/><geometry><cylinder radius="0.009" length="0.012"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.006" rpy="0 0 0"/><geometry><cylinder radius="0.009" length="0.012"/></geometry></collision>
  </link>
  <joint name="suction_tcp_joint" type="fixed">
    <parent link="suction_cup"/><child link="suction_tcp"/>
    <origin xyz="0 0 0.012" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: centre of the cup's tip face; z = approach -->
  <link name="suction_tcp">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="iiwa_flange"/><child link="camera_link"/>
    <origin xyz="0.075 0 0.03" rpy="0 0 0"/>
  </joint>
  <!-- wrist camera body beside the stem (on the flange's +x side), axes parallel to the flange; lens face = +z face -->
  <link name="camera_link">
    <inertial><origin xyz="0 0 -0.0125" rpy="0 0 0"/><mass value="0.06"/><inertia ixx="2.1125e-05" ixy="0" ixz="0" iyy="7.625e-06" iyz="0" izz="2.25e-05"/></inertial>
    <visual><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.03 0.06 0.025"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.03 0.06 0.025"/></geometry></collision>
  </link>
  <joint name="camera_optical" type="fixed">
    <parent link="camera_link"/><child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="0 0 -1.57079633"/>
  </joint>
  <!-- optical frame: z forward (= flange z), x right (= -flange y), y down (= flange x) -->
  <link name="camera_optical_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
</robot>
