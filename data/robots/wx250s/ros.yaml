# How wsort's exported plans reach this robot's ROS 2 driver (wsort export / sort --trajectory-out / replay).
# Interbotix's driver for the wx250s: interbotix_xs_sdk (xsarm_control), with Interbotix's ros2_control stack on top
# (interbotix_xsarm_ros_control, what their MoveIt set-up uses) for the arm's joint_trajectory_controller.
version: 1
driver: Interbotix X-Series (xs_sdk + interbotix_xsarm_ros_control), namespace /wx250s
# trajectory_msgs/msg/JointTrajectory, one per move. Not xs_sdk's own commands/joint_trajectory: its executor times
# the points from time_from_start.nanosec alone (sec is ignored), so a move longer than 1 s would stall.
trajectory_topic: /wx250s/arm_controller/joint_trajectory
tool:                                   # the gripper as xs_sdk takes it (Interbotix's Python API does the same)
  topic: /wx250s/commands/joint_single
  type: interbotix_xs_msgs/msg/JointSingleCommand
  name: gripper                         # the gripper motor's name in the motor config
  grip: -250.0                          # PWM, closing (Interbotix's default gripper pressure 0.5: 150 + 0.5 x 200)
  release: 250.0                        # PWM, opening
