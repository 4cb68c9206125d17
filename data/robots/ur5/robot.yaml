# Universal Robots UR5 (CB3) with a generic two-finger parallel gripper on tool0 and a wrist camera.
# README.md beside this file says where every number comes from. Frames: the cell frame has x forward, y left,
# z up, metres, table top z = 0; `base` places the robot's base frame (base_link, REP-103) in it.
version: 2
name: ur5
description: Universal Robots UR5, generic two-finger parallel gripper, wrist camera
urdf: ur5.urdf
base:                              # on its own stand at table height, behind the table's back edge (x = -0.15)
  xyz: [-0.25, 0.0, 0.0]           # m
  yaw_deg: 0.0                     # base_link x along the cell's x (the arm stretches along +x at q = 0)
footprint:                         # the UR5's 149 mm round base plate [m]
  x: [-0.325, -0.175]
  y: [-0.075, 0.075]
arm_joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
# the names the ROS 2 driver (Universal_Robots_ROS2_Driver / ur_description) uses: the same as the URDF's
ros_joint_names: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
tool_frame: gripper_tcp            # between the fingertips, on wrist 3's axis, 107 mm out from tool0
approach_axis: +z                  # tool0's z, out of the flange
reference_axis: +y                 # the fingers' closing axis
tool:
  kind: two_finger
  joints: [left_finger_joint, right_finger_joint]
  sign: [1.0, -1.0]                # finger joint position = sign * (gap / 2 + pad_offset)
  pad_offset: 0.010                # m, pad thickness: joint value at zero gap
  open_gap: 0.040                  # m, pad to pad, while approaching (the fingers open to 60 mm)
  force: 1.0                       # N, as wx250s: 2 N of friction hold a 10 g cube many times over
  speed: 0.08                      # m/s per finger, as wx250s
  actuation_time: 0.25             # s, to close on an object or open to release it
  grasp_depth: 0.0085              # m, tool frame below the cube's top face (pad tips 3.5 mm over the table)
  reach: 0.07                      # m, bound on how far past the tool frame fingers or a held cube reach
cameras:
  wrist:                           # eye-in-hand, on the gripper body; optical frame (z forward, x right, y down)
    frame: camera_optical_frame
    width: 640
    height: 480
    hfov_deg: 60.0
    near: 0.01
    far: 2.0
limits:                            # competition limits, every arm joint
  velocity: 3.15                   # rad/s: UR5 joint speed (180 deg/s class; 3.15 as in UR's ROS description)
  acceleration: 5.0                # rad/s^2: UR publishes none; ur_description's joint_limits.yaml value (README)
home: [0.0, -2.0, 2.2, -1.77, -1.5708, 1.5708]   # rad; elbow up, tool down 0.21 m over the table's back part
capture:                           # tool pose from which the wrist camera sees the recognition area
  position: [0.175, 0.0, 0.3006]   # m; the camera is then at (0.22, 0, 0.3676) looking straight down
  yaw_deg: 0.0
ik_seeds:                          # rad; elbow up with the wrist down, and elbow up with the wrist flipped
  - [0.0, -1.4, 2.1, -2.3, -1.5708, 1.5708]
  - [0.0, -1.0, 1.6, 1.0, 1.5708, -1.5708]
self_collision_ignore:             # bolted together (gripper on the flange face): touching by design
  - [wrist_3_link, gripper_link]
