"""A robot as data: the folder ``data/robots/<name>/`` with its URDF, ``robot.yaml`` and a README.

``robot.yaml`` (version 2) holds what no URDF says: which joints are the arm, the tool frame and its approach
axis, the tool (a two-finger gripper or a suction cup), the camera mounts, the competition's joint limits, the
home and capture poses, and where the base stands in the cell frame. Everything else a stage needs (the joint
that turns the tool about its approach axis, the IK branches, the wrist joints) is derived from the kinematics
(:mod:`wsort.robots.derived`); no module of wsort names a robot, a joint index or a finger.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from wsort.config.validate import FileModel
from wsort.tools import SuctionCup, Tool, TwoFingerGripper

ROBOT_FILE_VERSION = 2
AXES = ("+x", "-x", "+y", "-y", "+z", "-z")
AxisName = Literal["+x", "-x", "+y", "-y", "+z", "-z"]
PYBULLET_DATA = "pybullet_data:"  # a URDF that PyBullet ships: pybullet_data:franka_panda/panda.urdf


def axis_vector(name: str) -> np.ndarray:
    """The unit vector of ``"+x"``, ``"-z"``, ... shape (3,)."""
    v = np.zeros(3)
    v["xyz".index(name[1])] = 1.0 if name[0] == "+" else -1.0
    return v


class BasePlacement(FileModel):
    """Where the robot's base frame stands in the cell frame: a translation [m] and a turn about z [deg]."""

    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_deg: float = 0.0

    def T_base_to_cell(self) -> np.ndarray:
        """Shape (4, 4)."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:3, 3] = self.xyz
        return T


class Footprint(FileModel):
    """An axis-aligned rectangle of the cell frame [m]."""

    x: tuple[float, float]
    y: tuple[float, float]


class CameraMount(FileModel):
    """A camera on the robot: an existing URDF frame, or a mount on a link (``parent``, ``xyz`` [m], ``rpy``
    [rad]); the frame is the optical frame (z forward, x right, y down, OpenCV's convention)."""

    frame: str | None = None
    parent: str | None = None
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    width: int = Field(640, ge=16)
    height: int = Field(480, ge=16)
    hfov_deg: float = Field(60.0, gt=1, lt=179)
    near: float = Field(0.01, gt=0)
    far: float = Field(2.0, gt=0)

    @model_validator(mode="after")
    def _one_way(self) -> CameraMount:
        if (self.frame is None) == (self.parent is None):
            raise ValueError("give either frame (a URDF frame) or parent (a link) with xyz and rpy")
        return self


class FrameMount(FileModel):
    """A frame fixed on a URDF link: ``parent`` link, then translation ``xyz`` [m] and rotation ``rpy`` [rad]."""

    parent: str
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


class Cameras(FileModel):
    """The robot's cameras: the wrist camera every stage uses."""

    wrist: CameraMount


class LimitsSpec(FileModel):
    """The competition's joint limits: one value for every arm joint, or one per joint; optionally position
    limits [rad] per joint, ``[low, high]``, narrower than the URDF's (a maker's published range)."""

    velocity: float | tuple[float, ...]  # [rad/s]
    acceleration: float | tuple[float, ...]  # [rad/s^2]
    position: tuple[tuple[float, float], ...] | None = None  # [rad]


class CapturePose(FileModel):
    """The tool pose from which the wrist camera sees the recognition area: position [m] in the cell frame,
    the tool pointing straight down, turned by ``yaw_deg``."""

    position: tuple[float, float, float]
    yaw_deg: float = 0.0


class RobotFile(FileModel):
    """The contents of a robot.yaml (version 2)."""

    version: Literal[2]
    name: str = Field(min_length=1)
    description: str = ""
    urdf: str
    base: BasePlacement = BasePlacement()
    footprint: Footprint | None = None
    arm_joints: tuple[str, ...] = Field(min_length=1)
    ros_joint_names: tuple[str, ...] | None = None
    tool_frame: str
    tool_mount: FrameMount | None = None
    approach_axis: AxisName
    reference_axis: AxisName
    tool: Tool
    cameras: Cameras
    limits: LimitsSpec
    home: tuple[float, ...]
    capture: CapturePose | None = None
    ik_seeds: tuple[tuple[float, ...], ...] = ()
    self_collision_ignore: tuple[tuple[str, str], ...] = ()

    @model_validator(mode="after")
    def _consistent(self) -> RobotFile:
        n = len(self.arm_joints)
        if len(self.home) != n:
            raise ValueError(f"home: expected {n} joint values (one per arm joint), got {len(self.home)}")
        for i, s in enumerate(self.ik_seeds):
            if len(s) != n:
                raise ValueError(f"ik_seeds[{i}]: expected {n} joint values, got {len(s)}")
        for key in ("velocity", "acceleration"):
            v = getattr(self.limits, key)
            vals = (v,) * n if isinstance(v, (int, float)) else v
            if len(vals) != n or not all(x > 0 and math.isfinite(x) for x in vals):
                raise ValueError(f"limits.{key}: expected one positive number or {n} of them")
        pos = self.limits.position
        if pos is not None and (len(pos) != n or any(not lo < hi for lo, hi in pos)):
            raise ValueError(f"limits.position: expected {n} pairs [low, high] with low < high")
        if self.ros_joint_names is not None and len(self.ros_joint_names) != n:
            raise ValueError(f"ros_joint_names: expected {n} names, got {len(self.ros_joint_names)}")
        if self.approach_axis[1] == self.reference_axis[1]:
            raise ValueError("reference_axis: must be perpendicular to approach_axis")
        return self


@dataclass(frozen=True)
class RobotSpec:
    """A loaded robot folder.

    Attributes:
        file: What robot.yaml says.
        folder: The robot's folder.
        urdf: The URDF file.
        package_dirs: Folders that ``package://`` mesh paths of the URDF are resolved against.
    """

    file: RobotFile
    folder: Path
    urdf: Path
    package_dirs: tuple[Path, ...] = ()

    @property
    def name(self) -> str:
        return self.file.name

    @property
    def arm_joints(self) -> tuple[str, ...]:
        return self.file.arm_joints

    @property
    def dof(self) -> int:
        return len(self.file.arm_joints)

    @property
    def tool_frame(self) -> str:
        return self.file.tool_frame

    @property
    def tool(self) -> TwoFingerGripper | SuctionCup:
        return self.file.tool

    @property
    def home(self) -> tuple[float, ...]:
        return self.file.home

    @property
    def ik_seeds(self) -> tuple[tuple[float, ...], ...]:
        return self.file.ik_seeds

    @property
    def wrist_camera(self) -> CameraMount:
        return self.file.cameras.wrist

    @property
    def locked_joints(self) -> tuple[str, ...]:
        """URDF joints that are not arm joints and do not move the tool frame (the fingers)."""
        return self.file.tool.locked_joints

    @property
    def approach(self) -> np.ndarray:
        """The approach axis in the tool frame, shape (3,)."""
        return axis_vector(self.file.approach_axis)

    @property
    def reference(self) -> np.ndarray:
        """The reference (yaw) axis in the tool frame, shape (3,)."""
        return axis_vector(self.file.reference_axis)

    def T_base_to_cell(self) -> np.ndarray:
        """Where the base stands in the cell frame, shape (4, 4)."""
        return self.file.base.T_base_to_cell()

    def velocity_limits(self) -> tuple[float, ...]:
        """[rad/s] per arm joint."""
        v = self.file.limits.velocity
        return (float(v),) * self.dof if isinstance(v, (int, float)) else tuple(float(x) for x in v)

    def acceleration_limits(self) -> tuple[float, ...]:
        """[rad/s^2] per arm joint."""
        a = self.file.limits.acceleration
        return (float(a),) * self.dof if isinstance(a, (int, float)) else tuple(float(x) for x in a)


__all__ = ["AXES", "ROBOT_FILE_VERSION", "BasePlacement", "CameraMount", "CapturePose", "FrameMount", "LimitsSpec", "RobotFile",
           "RobotSpec", "axis_vector"]
