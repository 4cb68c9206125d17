# Interbotix WidowX 250 6DOF. See urdf/README.md for how the model was derived.
version: 1
name: wx250s
urdf: urdf/wx250s.urdf
arm_joints: [waist, shoulder, elbow, forearm_roll, wrist_angle, wrist_rotate]
finger_joints: [left_finger, right_finger]
finger_sign: [1.0, -1.0]           # finger joint position = sign * (gap / 2 + finger_pad_offset)
finger_pad_offset: 0.010           # m, inner pad thickness: joint value at zero gap
tool_frame: ee_gripper_link
camera_frame: camera_optical_frame
camera_link: camera_link
# the tool frame's approach axis (pointing down at a top-down grasp) is its +x axis
approach_axis: x
home: [0.0, -1.1, 1.55, 0.0, 0.5, 0.0]       # rad; a folded pose clear of the table
ik_seeds:                                    # rad; starting points for the IK branches
  - [0.0, 0.0, 0.0, 0.0, 1.5708, 0.0]        # elbow up, wrist down
  - [0.0, -0.5, 0.5, 0.0, 1.5708, 0.0]
  - [0.0, 0.5, -0.5, 0.0, 1.5708, 0.0]
  - [0.0, 0.0, 0.0, 3.1416, -1.5708, 0.0]    # forearm rolled over, wrist flipped
