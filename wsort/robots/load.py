"""Finding and loading robot folders: ``data/robots/<name>/robot.yaml``, or any folder holding a robot.yaml."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from wsort.config.validate import load_model
from wsort.errors import ConfigError, UnknownNameError
from wsort.resources import data_path
from wsort.robots.spec import PYBULLET_DATA, RobotFile, RobotSpec

ROBOT_FILE = "robot.yaml"


def robot_names() -> list[str]:
    """The robots installed under ``data/robots/``, sorted."""
    root = data_path("robots")
    return sorted(p.name for p in root.iterdir() if (p / ROBOT_FILE).is_file()) if root.is_dir() else []


def robot_folder(name_or_path: str | Path) -> Path:
    """The folder of a robot given by name (``data/robots/<name>``) or by a path to its folder or robot.yaml.

    Raises:
        UnknownNameError: No such robot; the message lists the installed ones.
    """
    p = Path(name_or_path)
    if p.name == ROBOT_FILE:
        p = p.parent
    if (p / ROBOT_FILE).is_file() and (p.is_absolute() or len(p.parts) > 1):
        return p
    folder = data_path("robots", str(name_or_path))
    if (folder / ROBOT_FILE).is_file():
        return folder
    raise UnknownNameError("robot", str(name_or_path), robot_names(), data_path("robots"),
                           hint=f" (and not a folder holding a {ROBOT_FILE})")


@cache
def load_robot(name_or_path: str | Path) -> RobotSpec:
    """Load a robot folder (by name or path).

    Raises:
        UnknownNameError: No such robot.
        ConfigError: Its robot.yaml is invalid or names a URDF that does not exist (file and key named).
    """
    folder = robot_folder(name_or_path)
    path = folder / ROBOT_FILE
    file = load_model(path, RobotFile)
    package_dirs: tuple[Path, ...] = (folder,)
    if file.urdf.startswith(PYBULLET_DATA):
        import pybullet_data

        shipped = Path(pybullet_data.getDataPath())
        urdf = shipped / file.urdf[len(PYBULLET_DATA):]
        package_dirs = (urdf.parent, shipped)
    else:
        urdf = (folder / file.urdf).resolve()
    if not urdf.is_file():
        raise ConfigError(path, "urdf", f"file {urdf} does not exist")
    return RobotSpec(file=file, folder=folder.resolve(), urdf=urdf, package_dirs=package_dirs)


__all__ = ["ROBOT_FILE", "load_robot", "robot_folder", "robot_names"]
