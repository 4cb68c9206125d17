"""Robots as data: loading a robot folder (``data/robots/<name>/``) and the facts derived from its kinematics."""

from wsort.robots.load import load_robot, robot_folder, robot_names
from wsort.robots.spec import CameraMount, RobotFile, RobotSpec, axis_vector

__all__ = ["CameraMount", "RobotFile", "RobotSpec", "axis_vector", "load_robot", "robot_folder", "robot_names"]
