"""ROS 2 out and back in: a run's commands as ROS 2 messages (YAML in ``ros2 topic pub`` layout, rosbag2 bags via
``rosbags``), and any such file replayed open loop in the simulated cell.

One concept per module: the neutral :class:`RobotProgram` (``program``), recording it from a run (``recorder``),
what the driver takes (``driver``, ``messages``), what it refuses (``checks``), the two file forms (``yaml_io``,
``bag``), exporting and loading (``export``, ``load``) and the replay (``replay``).
"""

from wsort.ros.bag import read_bag, write_bag
from wsort.ros.checks import LimitUse, check_joint_names, check_program_limits
from wsort.ros.driver import RosDriver, ToolTopic, load_driver, ros_joint_names
from wsort.ros.export import ExportSummary, export_program, program_from_results, run_metadata
from wsort.ros.load import load_program, read_messages
from wsort.ros.messages import RosMessage, messages_program, program_messages
from wsort.ros.program import RobotProgram, ToolCommand, TrajectoryCommand, program_from_joint_log, resample
from wsort.ros.recorder import RecordingCell
from wsort.ros.replay import CubeComparison, ReplayResult, replay
from wsort.ros.yaml_io import read_program_yaml, write_program_yaml

__all__ = [
    "CubeComparison",
    "ExportSummary",
    "LimitUse",
    "RecordingCell",
    "ReplayResult",
    "RobotProgram",
    "RosDriver",
    "RosMessage",
    "ToolCommand",
    "ToolTopic",
    "TrajectoryCommand",
    "check_joint_names",
    "check_program_limits",
    "export_program",
    "load_driver",
    "load_program",
    "messages_program",
    "program_from_joint_log",
    "program_from_results",
    "program_messages",
    "read_bag",
    "read_messages",
    "read_program_yaml",
    "replay",
    "resample",
    "ros_joint_names",
    "run_metadata",
    "write_bag",
    "write_program_yaml",
]
