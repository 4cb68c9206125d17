# Franka Emika Panda with its two-finger hand and a wrist camera, from the model PyBullet ships
# (pybullet_data franka_panda/panda.urdf, mesh geometry; not copied here).
# README.md beside this file says where every number comes from. Frames: the cell frame has x forward, y left,
# z up, metres, table top z = 0; `base` places the robot's base frame (panda_link0) in it.
version: 2
name: panda
description: Franka Emika Panda, Franka Hand (two fingers), wrist camera (pybullet_data model)
urdf: pybullet_data:franka_panda/panda.urdf
base:                              # on its own stand at table height, behind the table's back edge (x = -0.15)
  xyz: [-0.32, 0.0, 0.0]           # m
  yaw_deg: 0.0
footprint:                         # panda_link0's collision mesh, x -0.154..0.072, y -0.095..0.095 around the base [m]
  x: [-0.474, -0.248]
  y: [-0.095, 0.095]
arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
# franka_ros / franka_ros2 with arm_id "panda" name the joints like the URDF (an FR3 would be fr3_joint1..7)
ros_joint_names: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
tool_frame: panda_tcp              # mounted below: Franka's default TCP, between the fingertips
tool_mount:
  parent: panda_hand
  xyz: [0.0, 0.0, 0.1034]          # m, flange to TCP (Franka's F_T_EE); the fingertips end 8.8 mm further
  rpy: [0.0, 0.0, 0.0]
approach_axis: +z                  # panda_hand's z, out of the flange (joint 7's axis)
reference_axis: +y                 # the fingers' closing axis
tool:
  kind: two_finger
  joints: [panda_finger_joint1, panda_finger_joint2]
  sign: [1.0, 1.0]                 # the two joints' axes are +y and -y: each opens with a positive value
  pad_offset: 0.0                  # m, the fingers' inner faces meet at joint value 0 (gap = 2 * joint)
  open_gap: 0.032                  # m, pad to pad, while approaching (the hand opens to 80 mm): 6 mm each side of a
                                   # 2 cm cube; with 40 mm its wide fingers could not pass between close cubes in 3 of 20 random scenes
  force: 1.0                       # N, as wx250s
  speed: 0.08                      # m/s per finger, as wx250s (for the physics)
  actuation_time: 0.25             # s
  grasp_depth: 0.0077              # m, tool frame below the cube's top face (fingertips 3.5 mm over the table)
  reach: 0.07                      # m, bounds the fingers (open or closed) and a held cube past the TCP lever
cameras:
  wrist:                           # eye-in-hand on the hand's side; optical frame (z forward, x right, y down)
    parent: panda_hand
    xyz: [0.05, 0.0, 0.04]         # m, beside the hand body (|x| <= 0.032), 0.063 m above the TCP
    rpy: [0.0, 0.0, -1.5707963267948966]   # z = hand z, x = -hand y, y = hand x
    width: 640
    height: 480
    hfov_deg: 60.0
    near: 0.01
    far: 2.0
limits:                            # competition limits per arm joint: Franka's published Panda limits
  velocity: [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100]   # rad/s
  acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]             # rad/s^2
  # rad: Franka's published position limits (the URDF's safety_controller soft limits; its <limit> tags are ~4 deg wider)
  position: [[-2.8973, 2.8973], [-1.7628, 1.7628], [-2.8973, 2.8973], [-3.0718, -0.0698], [-2.8973, 2.8973], [-0.0175, 3.7525], [-2.8973, 2.8973]]
home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # rad; Franka's "ready" pose, hand down 0.49 m up
capture:                           # tool pose from which the wrist camera sees the recognition area
  position: [0.27, 0.0, 0.3042]    # m; the camera is then at (0.22, 0, 0.3676) looking straight down
  yaw_deg: 0.0
ik_seeds:                          # rad; elbow up, wrist down (hand at either of its two camera-side yaws)
  - [0.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.785]
  - [0.0, 0.15, 0.0, -1.95, 0.0, 2.1, -2.356]
self_collision_ignore:             # the hand is bolted to link 7 (through the frame-only link 8): their
  - [panda_link7, panda_hand]      # convex collision meshes overlap by 25 mm at every configuration
