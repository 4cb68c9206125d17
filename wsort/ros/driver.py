"""Which topics and message types a robot's ROS 2 driver takes: ``data/robots/<name>/ros.yaml`` (optional).

A robot folder may hold a ``ros.yaml`` (version 1) naming the arm's trajectory topic and the tool's command topic,
message type and values; its joint names are robot.yaml's ``ros_joint_names`` (the URDF's arm joints when absent).
A folder without one gets the generic ros2_control set-up: a ``joint_trajectory_controller`` on
``/joint_trajectory_controller/joint_trajectory``; a suction cup as a ``std_msgs/msg/Bool`` on ``/vacuum`` (true:
vacuum on), which an IO bridge of the driver turns into its digital output; a gripper as a
``std_msgs/msg/Float64MultiArray`` (a ros2_control forward position controller's ``commands``) carrying the
pad-to-pad opening [m].
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from wsort.config.validate import FileModel, load_model
from wsort.robots.spec import RobotSpec

ROS_FILE = "ros.yaml"
JOINT_TRAJECTORY = "trajectory_msgs/msg/JointTrajectory"
JOINT_SINGLE_COMMAND = "interbotix_xs_msgs/msg/JointSingleCommand"
BOOL = "std_msgs/msg/Bool"
FLOAT64_ARRAY = "std_msgs/msg/Float64MultiArray"
ToolMessageType = Literal["trajectory_msgs/msg/JointTrajectory", "interbotix_xs_msgs/msg/JointSingleCommand",
                          "std_msgs/msg/Bool", "std_msgs/msg/Float64MultiArray"]


class ToolTopic(FileModel):
    """The tool's command: topic, message type and the values that grip and release.

    Attributes:
        topic: e.g. ``/wx250s/gripper_controller/joint_trajectory``.
        type: ``trajectory_msgs/msg/JointTrajectory`` (a gripper's joint_trajectory_controller: joint ``name`` to
            the value over the tool's actuation time), ``interbotix_xs_msgs/msg/JointSingleCommand`` (``name``,
            ``cmd``), ``std_msgs/msg/Bool`` (true grips) or ``std_msgs/msg/Float64MultiArray`` (``data: [value]``).
        name: The tool joint's name (JointTrajectory, JointSingleCommand).
        grip: Value that grips (PWM, current or an opening [m], as the driver takes it; unused for Bool).
        release: Value that releases.
    """

    topic: str = Field(min_length=1)
    type: ToolMessageType
    name: str = "gripper"
    grip: float = 0.0
    release: float = 1.0


class RosDriver(FileModel):
    """A robot's ROS 2 driver as wsort's exports address it (``ros.yaml``, version 1)."""

    version: Literal[1] = 1
    driver: str = "ros2_control joint_trajectory_controller"
    trajectory_topic: str = Field("/joint_trajectory_controller/joint_trajectory", min_length=1)
    tool: ToolTopic


def default_tool(robot: RobotSpec) -> ToolTopic:
    """The generic ros2_control tool command of a robot folder without a ros.yaml (see the module doc)."""
    tool = robot.tool
    if tool.kind == "suction":
        return ToolTopic(topic="/vacuum", type="std_msgs/msg/Bool", grip=1.0, release=0.0)
    return ToolTopic(topic="/gripper_controller/commands", type="std_msgs/msg/Float64MultiArray", grip=0.0,
                     release=float(tool.open_gap))


def load_driver(robot: RobotSpec) -> RosDriver:
    """The robot's ROS 2 driver profile: its folder's ros.yaml, or the generic ros2_control one.

    Raises:
        ConfigError: ros.yaml is invalid (file and key named).
    """
    path = robot.folder / ROS_FILE
    if path.is_file():
        return load_model(path, RosDriver)
    return RosDriver(driver="ros2_control joint_trajectory_controller",
                     trajectory_topic="/joint_trajectory_controller/joint_trajectory", tool=default_tool(robot))


def ros_joint_names(robot: RobotSpec) -> tuple[str, ...]:
    """The arm joints as the robot's ROS 2 driver names them (robot.yaml ``ros_joint_names``, else the URDF's)."""
    return robot.file.ros_joint_names or robot.arm_joints


__all__ = ["BOOL", "FLOAT64_ARRAY", "JOINT_SINGLE_COMMAND", "JOINT_TRAJECTORY", "ROS_FILE", "RosDriver", "ToolTopic",
           "default_tool", "load_driver", "ros_joint_names"]
