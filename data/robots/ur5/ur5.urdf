<?xml version="1.0"?>
<!-- Universal Robots UR5 (CB3), primitive collision geometry, a generic two-finger parallel gripper on tool0
     and a wrist camera. Joint origins, limits, masses and centres of mass: see README.md beside this file. -->
<robot name="ur5">
  <material name="grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="blue"><color rgba="0.35 0.55 0.8 1"/></material>
  <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
  <!-- REP-103 base frame (frame only) -->
  <link name="base_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="base_link-base_link_inertia" type="fixed">
    <parent link="base_link"/><child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265"/>
  </joint>
  <link name="base_link_inertia">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="4"/><inertia ixx="0.00443333333" ixy="0" ixz="0" iyy="0.00443333333" iyz="0" izz="0.0072"/></inertial>
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.08"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.08"/></geometry></collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318531" upper="6.28318531" velocity="3.15" effort="150"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 -0.00193 -0.02561" rpy="0 0 0"/><mass value="3.7"/><inertia ixx="0.0149723583" ixy="0" ixz="0" iyy="0.0149723583" iyz="0" izz="0.01040625"/></inertial>
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318531" upper="6.28318531" velocity="3.15" effort="150"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="-0.2125 0 0.11336" rpy="0 1.57079633 0"/><mass value="8.393"/><inertia ixx="0.133885835" ixy="0" ixz="0" iyy="0.133885835" iyz="0" izz="0.0151074"/></inertial>
    <visual><origin xyz="0 0 0.136" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.108"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.136" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.108"/></geometry></collision>
    <visual><origin xyz="-0.2125 0 0.13585" rpy="0 1.57079633 0"/><geometry><cylinder radius="0.045" length="0.31"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.2125 0 0.13585" rpy="0 1.57079633 0"/><geometry><cylinder radius="0.045" length="0.31"/></geometry></collision>
    <visual><origin xyz="-0.425 0 0.13" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="-0.425 0 0.13" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry></collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" velocity="3.15" effort="150"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="forearm_link">
    <inertial><origin xyz="-0.24225 0 0.0265" rpy="0 1.57079633 0"/><mass value="2.33"/><inertia ixx="0.0312168035" ixy="0" ixz="0" iyy="0.0312168035" iyz="0" izz="0.004095"/></inertial>
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
    <visual><origin xyz="-0.2 0 0.0165" rpy="0 1.57079633 0"/><geometry><cylinder radius="0.038" length="0.29"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.2 0 0.0165" rpy="0 1.57079633 0"/><geometry><cylinder radius="0.038" length="0.29"/></geometry></collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0.10915" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318531" upper="6.28318531" velocity="3.15" effort="28"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 -0.01634 -0.0018" rpy="0 0 0"/><mass value="1.219"/><inertia ixx="0.00201388958" ixy="0" ixz="0" iyy="0.00201388958" iyz="0" izz="0.0021942"/></inertial>
    <visual><origin xyz="0 0 -0.0375" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.165"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 -0.0375" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.165"/></geometry></collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 -0.09465 0" rpy="1.57079633 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318531" upper="6.28318531" velocity="3.15" effort="28"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0.01634 -0.0018" rpy="0 0 0"/><mass value="1.219"/><inertia ixx="0.00183103958" ixy="0" ixz="0" iyy="0.00183103958" iyz="0" izz="0.0021942"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry></collision>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0.0823 0" rpy="1.57079633 3.14159265 3.14159265"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318531" upper="6.28318531" velocity="3.15" effort="28"/>
    <dynamics damping="0" friction="0.0"/>
  </joint>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 0 -0.001159" rpy="0 0 0"/><mass value="0.1879"/><inertia ixx="8.06247583e-05" ixy="0" ixz="0" iyy="8.06247583e-05" iyz="0" izz="0.000132117187"/></inertial>
    <visual><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.0375" length="0.035"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 -0.02" rpy="0 0 0"/><geometry><cylinder radius="0.0375" length="0.035"/></geometry></collision>
  </link>
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/><child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.57079633 -1.57079633"/>
  </joint>
  <!-- ROS-Industrial flange frame (x out of the flange) -->
  <link name="flange">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.57079633 0 1.57079633"/>
  </joint>
  <!-- ROS-Industrial tool0 (z out of the flange), the gripper's mounting face -->
  <link name="tool0">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="gripper_mount" type="fixed">
    <parent link="tool0"/><child link="gripper_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_link">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.00034" ixy="0" ixz="0" iyy="0.0001525" iyz="0" izz="0.0003125"/></inertial>
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.05 0.1 0.06"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.05 0.1 0.06"/></geometry></collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="left_finger_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.012" upper="0.04" velocity="0.1" effort="20"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="left_finger_link">
    <inertial><origin xyz="0 -0.005 0.0275" rpy="0 0 0"/><mass value="0.02"/><inertia ixx="5.20833333e-06" ixy="0" ixz="0" iyy="5.70833333e-06" iyz="0" izz="8.33333333e-07"/></inertial>
    <visual><origin xyz="0 -0.005 0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.055"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 -0.005 0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.055"/></geometry></collision>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="gripper_link"/><child link="right_finger_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="-0.012" velocity="0.1" effort="20"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="right_finger_link">
    <inertial><origin xyz="0 0.005 0.0275" rpy="0 0 0"/><mass value="0.02"/><inertia ixx="5.20833333e-06" ixy="0" ixz="0" iyy="5.70833333e-06" iyz="0" izz="8.33333333e-07"/></inertial>
    <visual><origin xyz="0 0.005 0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.055"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.005 0.0275" rpy="0 0 0"/><geometry><box size="0.02 0.01 0.055"/></geometry></collision>
  </link>
  <joint name="gripper_tcp_joint" type="fixed">
    <parent link="gripper_link"/><child link="gripper_tcp"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <!-- tool frame: between the fingertips, 8 mm short of their ends; z = approach, y = closing axis -->
  <link name="gripper_tcp">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="gripper_link"/><child link="camera_link"/>
    <origin xyz="-0.045 0 0.04" rpy="0 0 0"/>
  </joint>
  <!-- wrist camera body, axes parallel to tool0; its lens face is the +z face -->
  <link name="camera_link">
    <inertial><origin xyz="0 0 -0.0125" rpy="0 0 0"/><mass value="0.06"/><inertia ixx="2.1125e-05" ixy="0" ixz="0" iyy="7.625e-06" iyz="0" izz="2.25e-05"/></inertial>
    <visual><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.03 0.06 0.025"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.03 0.06 0.025"/></geometry></collision>
  </link>
  <joint name="camera_optical" type="fixed">
    <parent link="camera_link"/><child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="0 0 -1.57079633"/>
  </joint>
  <!-- optical frame: z forward (= tool0 z), x right (= -tool0 y), y down (= tool0 x) -->
  <link name="camera_optical_frame">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/></inertial>
  </link>
</robot>
