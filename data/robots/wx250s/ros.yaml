# How wsort's exported plans reach this robot's ROS 2 driver (wsort export / sort --trajectory-out / replay).
# Interbotix's driver for the wx250s: interbotix_xs_sdk (what xsarm_control runs) with Interbotix's ros2_control
# stack on top, interbotix_xsarm_ros_control (what their MoveIt set-up uses): in namespace /wx250s an
# arm_controller and a gripper_controller, both joint_trajectory_controllers (controller_manager at 50 Hz).
version: 1
driver: Interbotix X-Series (interbotix_xsarm_ros_control over xs_sdk), namespace /wx250s
# trajectory_msgs/msg/JointTrajectory, one per move, to the arm's controller. Not xs_sdk's own
# commands/joint_trajectory: its executor times the points from time_from_start.nanosec alone (sec is ignored),
# so in a move longer than 1 s the (unsigned) difference wraps at each whole second: a pause of about 3.3 s.
trajectory_topic: /wx250s/arm_controller/joint_trajectory
tool:                                   # the gripper as that stack takes it: its left_finger joint [m]
  topic: /wx250s/gripper_controller/joint_trajectory
  type: trajectory_msgs/msg/JointTrajectory
  name: left_finger
  grip: 0.015                           # m, the joint's lower limit (Interbotix's URDF, as ours): fully closed,
                                        # so the fingers squeeze the cube (as the simulation commands them)
  release: 0.037                        # m, its upper limit: open
