"""Reading a robot program back from a YAML file or a bag folder, checked as the robot's driver would check it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from wsort.config import Cell
from wsort.errors import ConfigError
from wsort.ros.bag import read_bag
from wsort.ros.checks import check_program_limits
from wsort.ros.driver import load_driver, ros_joint_names
from wsort.ros.messages import RosMessage, messages_program
from wsort.ros.program import RobotProgram
from wsort.ros.yaml_io import read_program_yaml


def read_messages(path: str | Path) -> tuple[list[RosMessage], dict[str, Any]]:
    """The messages and wsort's metadata of a program file (YAML) or bag folder.

    Raises:
        ConfigError: Missing or unreadable.
    """
    p = Path(path)
    if p.is_dir():
        return read_bag(p)
    if not p.exists():
        raise ConfigError(p, None, "file not found (expected a wsort trajectory YAML file or a ROS 2 bag folder)")
    return read_program_yaml(p)


def load_program(path: str | Path, cell: Cell, messages: tuple[list[RosMessage], dict[str, Any]] | None = None,
                 ) -> RobotProgram:
    """The program of a file or bag for the cell's robot, refused where the driver would refuse it.

    Args:
        path: The YAML file or bag folder.
        cell: The cell: its robot's driver and joint names, its limits.
        messages: What :func:`read_messages` returned for ``path`` (read again when ``None``).

    Raises:
        TrajectoryRefused: Joint names the robot does not have, or a trajectory over the limits at its rate.
        ConfigError: Not a readable program.
    """
    msgs, meta = messages if messages is not None else read_messages(path)
    names = ros_joint_names(cell.robot)
    program = messages_program(msgs, load_driver(cell.robot), names, cell.robot.name, path, meta)
    check_program_limits(program, cell.limits.velocity, cell.limits.acceleration, names, path)
    return program


__all__ = ["load_program", "read_messages"]
