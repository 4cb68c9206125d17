# KUKA LBR iiwa 14 R820 with a suction cup on the media flange and a wrist camera.
# README.md beside this file says where every number comes from. Frames: the cell frame has x forward, y left,
# z up, metres, table top z = 0; `base` places the robot's base frame (iiwa_link_0, the mounting face) in it.
version: 2
name: iiwa14
description: KUKA LBR iiwa 14 R820, suction cup, wrist camera
urdf: iiwa14.urdf
base:                              # on its own stand at table height, behind the table's back edge (x = -0.15)
  xyz: [-0.36, 0.0, 0.0]           # m
  yaw_deg: 0.0
footprint:                         # link 0's collision cylinder (r 0.139 m, 15 mm behind the axis) [m]
  x: [-0.514, -0.236]
  y: [-0.139, 0.139]
arm_joints: [iiwa_joint_1, iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5, iiwa_joint_6, iiwa_joint_7]
# the names of KUKA's own ROS 2 driver (kroshu/kuka_drivers with kuka_robot_descriptions, kuka_lbr_iiwa_support);
# the URDF keeps Drake's names (iiwa_joint_1..7), whose description gave the masses
ros_joint_names: [joint_a1, joint_a2, joint_a3, joint_a4, joint_a5, joint_a6, joint_a7]
tool_frame: suction_tcp            # centre of the cup's tip face, on A7's axis, 117 mm past the flange face
approach_axis: +z                  # the flange's z
reference_axis: +y                 # the flange's y (a round cup has no preferred yaw; it fixes the camera's)
tool:
  kind: suction
  link: suction_cup
  diameter: 0.018                  # m, fits a 2 cm cube's face with 1 mm to spare each side
  vacuum_kpa: 60.0                 # kPa below ambient: a typical single-stage venturi ejector's working vacuum
  tilt_tolerance_deg: 10.0
  seal_distance: 0.002             # m, gap beyond which the seal is lost
  lip_compliance: 0.002            # m, the bellows lip flexes this far out of plane and still seals (a 60 mm ball: 1.4 mm)
  actuation_time: 0.15             # s, to build up or release the vacuum in a small cup
  grasp_depth: 0.001               # m, cup compression at a grasp
  reach: 0.03                      # m, a held cube's farthest corner is 0.024 m past the tool frame
cameras:
  wrist:                           # eye-in-hand, on the flange beside the stem; optical frame (z forward, x right, y down)
    frame: camera_optical_frame
    width: 640
    height: 480
    hfov_deg: 60.0
    near: 0.01
    far: 2.0
limits:                            # competition limits per arm joint (A1..A7)
  velocity: [1.4835, 1.4835, 1.7453, 1.3090, 2.2689, 2.3562, 2.3562]   # rad/s: KUKA's 85/85/100/75/130/135/135 deg/s
  acceleration: [8.57, 8.57, 8.74, 11.36, 12.23, 15.72, 15.72]         # rad/s^2: Drake's iiwa14 values (README)
home: [0.0, 0.3, 0.0, -1.7, 0.0, 1.1416, 0.0]   # rad; elbow up, cup down 0.40 m over the table's back part
capture:                           # tool pose from which the wrist camera sees the recognition area
  position: [0.295, 0.0, 0.3256]   # m; the camera is then at (0.22, 0, 0.3676) looking straight down
  yaw_deg: 0.0
ik_seeds:                          # rad; the planar elbow-up branch (A1 = A3 = A5 = 0) the picks use
  - [0.0, 1.0, 0.0, -1.5, 0.0, 0.6416, 0.0]
self_collision_ignore:             # bolted together (the vacuum adapter on the flange face): touching by design
  - [iiwa_link_7, suction_stem]
