# Interbotix WidowX 250 6DOF ("wx250s") with its stock parallel gripper and a wrist camera.
# README.md beside this file says where every number comes from. Frames: the cell frame has x forward, y left,
# z up, metres, table top z = 0; `base` places the robot's base frame in it.
version: 2
name: wx250s
description: Interbotix WidowX 250 6DOF, stock two-finger gripper, wrist camera
urdf: wx250s.urdf                  # relative to this folder (or pybullet_data:<path> for a model PyBullet ships)
base:                              # the robot's base frame in the cell frame
  xyz: [0.0, 0.0, 0.0]             # m
  yaw_deg: 0.0
footprint:                         # its mounting plate in the cell frame [m], kept clear
  x: [-0.06, 0.06]
  y: [-0.125, 0.125]
arm_joints: [waist, shoulder, elbow, forearm_roll, wrist_angle, wrist_rotate]
# the names its ROS 2 driver uses (Interbotix xsarm_control): the same as the URDF's
ros_joint_names: [waist, shoulder, elbow, forearm_roll, wrist_angle, wrist_rotate]
tool_frame: ee_gripper_link        # between the fingertips
approach_axis: +x                  # tool-frame axis pointing at the object (straight down at a top-down grasp)
reference_axis: +y                 # tool-frame axis whose direction in the table plane is the tool's yaw (closing axis)
tool:
  kind: two_finger
  joints: [left_finger, right_finger]
  sign: [1.0, -1.0]                # finger joint position = sign * (gap / 2 + pad_offset)
  pad_offset: 0.010                # m, inner pad thickness: joint value at zero gap
  open_gap: 0.040                  # m, pad to pad, while approaching an object
  force: 1.0                       # N, finger force limit: 2.4 N of friction hold a 10 g cube with >15x margin,
                                   # and a gentle squeeze keeps the contact solver converging (cell.yaml simulation:)
  speed: 0.08                      # m/s per finger: closes on a cube in ~0.13 s, slow enough not to shove it
  actuation_time: 0.25             # s, to close on an object or open to release it
  grasp_depth: 0.0085              # m, tool frame below the object's top face at a grasp (pad tips 3.5 mm over the table for a 2 cm cube)
  reach: 0.07                      # m, how far past the tool frame the tool or a held object can reach (collision lever bound)
cameras:
  wrist:                           # eye-in-hand; an existing URDF frame (optical: z forward, x right, y down)
    frame: camera_optical_frame
    width: 640
    height: 480
    hfov_deg: 60.0
    near: 0.01
    far: 2.0
limits:                            # the competition's "same maximum joint speed and acceleration", every arm joint
  velocity: 1.5                    # rad/s (one value, or one per arm joint)
  acceleration: 3.0                # rad/s^2
home: [0.0, -1.1, 1.55, 0.0, 0.5, 0.0]   # rad; a folded pose clear of the table
capture:                           # tool pose from which the wrist camera sees the recognition area
  position: [0.15, 0.0, 0.30]      # m, cell frame
  yaw_deg: 0.0
ik_seeds:                          # rad; optional extra starting points (branches are also found by seeded solves)
  - [0.0, 0.0, 0.0, 0.0, 1.5708, 0.0]
  - [0.0, -0.5, 0.5, 0.0, 1.5708, 0.0]
  - [0.0, 0.5, -0.5, 0.0, 1.5708, 0.0]
  - [0.0, 0.0, 0.0, 3.1416, -1.5708, 0.0]
