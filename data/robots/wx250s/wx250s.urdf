<?xml version="1.0"?>
<!-- Interbotix WidowX 250 6DOF (wx250s), primitive geometry. Kinematics, limits and masses from the
     published interbotix_xsarm_descriptions wx250s model; see urdf/README.md for how it was derived. -->
<robot name="wx250s">
  <material name="black"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="grey"><color rgba="0.45 0.45 0.48 1"/></material>
  <material name="dark"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.539"/><inertia ixx="0.0008085" ixy="0" ixz="0" iyy="0.0008085" iyz="0" izz="0.0012936"/></inertial>
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.12 0.12 0.06"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.12 0.12 0.06"/></geometry></collision>
    <visual><origin xyz="0 0 0.066" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.012"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0.066" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.012"/></geometry></collision>
  </link>
  <joint name="waist" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.072" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.141592653589793" effort="10"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="shoulder_link">
    <inertial><origin xyz="0 0 0.013" rpy="0 0 0"/><mass value="0.481"/><inertia ixx="0.000200737" ixy="0" ixz="0" iyy="0.000200737" iyz="0" izz="0.000347282"/></inertial>
    <visual><origin xyz="0 0 0.013" rpy="0 0 0"/><geometry><cylinder radius="0.038" length="0.026"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0 0 0.013" rpy="0 0 0"/><geometry><cylinder radius="0.038" length="0.026"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.03865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.884956" upper="1.989675" velocity="3.141592653589793" effort="20"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="upper_arm_link">
    <inertial><origin xyz="0.024875 0 0.125" rpy="0 0.196434 0"/><mass value="0.431"/><inertia ixx="0.00156542" ixy="0" ixz="0" iyy="0.00155195" iyz="0" izz="0.000101465"/></inertial>
    <visual><origin xyz="0.024875 0 0.125" rpy="0 0.196434 0"/><geometry><box size="0.035 0.04 0.204902"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0.024875 0 0.125" rpy="0 0.196434 0"/><geometry><box size="0.035 0.04 0.204902"/></geometry></collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="upper_forearm_link"/>
    <origin xyz="0.04975 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.146755" upper="1.605703" velocity="3.141592653589793" effort="15"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="upper_forearm_link">
    <inertial><origin xyz="0.0875 0 0" rpy="0 0 0"/><mass value="0.235"/><inertia ixx="4.79792e-05" ixy="0" ixz="0" iyy="0.000354948" iyz="0" izz="0.000354948"/></inertial>
    <visual><origin xyz="0.0875 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.035 0.035"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0.0875 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.035 0.035"/></geometry></collision>
  </link>
  <joint name="forearm_roll" type="revolute">
    <parent link="upper_forearm_link"/><child link="lower_forearm_link"/>
    <origin xyz="0.175 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.141592653589793" effort="2"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="lower_forearm_link">
    <inertial><origin xyz="0.0375 0 0" rpy="0 0 0"/><mass value="0.221"/><inertia ixx="4.25793e-05" ixy="0" ixz="0" iyy="6.73313e-05" iyz="0" izz="6.73313e-05"/></inertial>
    <visual><origin xyz="0.0375 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.034 0.034"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0.0375 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.034 0.034"/></geometry></collision>
  </link>
  <joint name="wrist_angle" type="revolute">
    <parent link="lower_forearm_link"/><child link="wrist_link"/>
    <origin xyz="0.075 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.745329" upper="2.146755" velocity="3.141592653589793" effort="5"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="wrist_link">
    <inertial><origin xyz="0.0325 0 0" rpy="0 0 0"/><mass value="0.085"/><inertia ixx="1.275e-05" ixy="0" ixz="0" iyy="1.50521e-05" iyz="0" izz="1.50521e-05"/></inertial>
    <visual><origin xyz="0.0325 0 0" rpy="0 0 0"/><geometry><box size="0.035 0.03 0.03"/></geometry><material name="black"/></visual>
    <collision><origin xyz="0.0325 0 0" rpy="0 0 0"/><geometry><box size="0.035 0.03 0.03"/></geometry></collision>
  </link>
  <joint name="wrist_rotate" type="revolute">
    <parent link="wrist_link"/><child link="gripper_link"/>
    <origin xyz="0.065 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.141592653589793" effort="1"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="gripper_link">
    <inertial><origin xyz="0.038 0 0" rpy="0 0 0"/><mass value="0.073"/><inertia ixx="5.475e-05" ixy="0" ixz="0" iyy="1.29271e-05" iyz="0" izz="5.67271e-05"/></inertial>
    <visual><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><box size="0.035 0.09 0.03"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><box size="0.035 0.09 0.03"/></geometry></collision>
  </link>
  <joint name="ee_arm" type="fixed">
    <parent link="gripper_link"/><child link="ee_arm_link"/>
    <origin xyz="0.043 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee_arm_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial>
  </link>
  <joint name="gripper_bar" type="fixed">
    <parent link="ee_arm_link"/><child link="fingers_link"/>
    <origin xyz="0.023 0 0" rpy="0 0 0"/>
  </joint>
  <link name="fingers_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial>
  </link>
  <joint name="ee_gripper" type="fixed">
    <parent link="fingers_link"/><child link="ee_gripper_link"/>
    <origin xyz="0.027575 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee_gripper_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial>
  </link>
  <joint name="left_finger" type="prismatic">
    <parent link="fingers_link"/><child link="left_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.015000" upper="0.037000" velocity="1" effort="5"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="left_finger_link">
    <inertial><origin xyz="0.0197875 -0.005 0" rpy="0 0 0"/><mass value="0.016"/><inertia ixx="7.78667e-07" ixy="0" ixz="0" iyy="1.97464e-06" iyz="0" izz="1.46264e-06"/></inertial>
    <visual><origin xyz="0.0197875 -0.005 0" rpy="0 0 0"/><geometry><box size="0.031575 0.01 0.022"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.0197875 -0.005 0" rpy="0 0 0"/><geometry><box size="0.031575 0.01 0.022"/></geometry></collision>
  </link>
  <joint name="right_finger" type="prismatic">
    <parent link="fingers_link"/><child link="right_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.037000" upper="-0.015000" velocity="1" effort="5"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="right_finger_link">
    <inertial><origin xyz="0.0197875 0.005 0" rpy="0 0 0"/><mass value="0.016"/><inertia ixx="7.78667e-07" ixy="0" ixz="0" iyy="1.97464e-06" iyz="0" izz="1.46264e-06"/></inertial>
    <visual><origin xyz="0.0197875 0.005 0" rpy="0 0 0"/><geometry><box size="0.031575 0.01 0.022"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.0197875 0.005 0" rpy="0 0 0"/><geometry><box size="0.031575 0.01 0.022"/></geometry></collision>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="ee_arm_link"/><child link="camera_link"/>
    <origin xyz="-0.017 0 0.07" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <inertial><origin xyz="-0.012 0 0" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1.27083e-06" ixy="0" ixz="0" iyy="8.54167e-07" iyz="0" izz="1.08333e-06"/></inertial>
    <visual><origin xyz="-0.012 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.03 0.025"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="-0.012 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.03 0.025"/></geometry></collision>
  </link>
  <joint name="camera_optical" type="fixed">
    <parent link="camera_link"/><child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <link name="camera_optical_frame">
    <inertial><origin xyz="0 0 0"/><mass value="0.0001"/><inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial>
  </link>
</robot>
