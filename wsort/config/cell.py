"""The sorting cell (data/cell.yaml): table, recognition area, colours, pads, objects, simulation settings."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import Field, model_validator

from wsort.config.fields import (
    Fraction,
    Interval,
    Name,
    NonNegative,
    Positive,
    PositiveInteger,
    Rgba,
    Size2,
    Vector2,
    Vector3,
    Version1,
)
from wsort.config.objects import Container, ContainerModel, ObjectKind, ObjectKindModel
from wsort.config.validate import FileModel, KeyProblem, load_model
from wsort.errors import ArgumentError, ConfigError, UnknownNameError
from wsort.resources import data_path
from wsort.robots.spec import RobotSpec

CELL_FILE_VERSION = 1
MIN_CUBE_EDGE = 0.001  # [m]: below a millimetre PyBullet's contacts are meaningless
MIN_CUBE_MASS = 1e-5  # [kg]: lighter bodies make the solver unstable
MIN_SIM_RATE_HZ = 60.0  # [Hz]: slower steps let the fingers tunnel through a cube
DEFAULT_PAD_COLOR_SCALE = 1.0
DEFAULT_SOLVER_ITERATIONS = 50
DEFAULT_SOLVER_ITERATIONS_GRIPPING = 500


@dataclass(frozen=True)
class Box2D:
    """An axis-aligned rectangle on the table, in metres in the base frame."""

    x: tuple[float, float]
    y: tuple[float, float]

    @property
    def center(self) -> tuple[float, float]:
        return ((self.x[0] + self.x[1]) / 2, (self.y[0] + self.y[1]) / 2)

    @property
    def size(self) -> tuple[float, float]:
        return (self.x[1] - self.x[0], self.y[1] - self.y[0])

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True when (x, y) lies inside, at least ``margin`` metres from every edge."""
        return (self.x[0] + margin <= x <= self.x[1] - margin) and (self.y[0] + margin <= y <= self.y[1] - margin)


@dataclass(frozen=True)
class Pad:
    """A placement area of one colour."""

    color: str
    area: Box2D


@dataclass(frozen=True)
class CameraSpec:
    width: int  # [px]
    height: int  # [px]
    hfov_deg: float  # horizontal field of view [deg]
    near: float  # [m]
    far: float  # [m]


@dataclass(frozen=True)
class SceneCameraSpec:
    """The fixed scene camera (eye-to-hand): where it is, where it looks and its image.

    Attributes:
        eye: Optical centre in the cell frame [m].
        target: The point of the cell it looks at [m] (the optical axis passes through it).
        up: A cell-frame direction that points up in the image (towards v = 0).
        camera: Image size [px], horizontal field of view [deg], clipping planes [m].
        name: The frame's name in files and recordings.
    """

    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    up: tuple[float, float, float]
    camera: CameraSpec
    name: str = "scene"

    def T_camera_to_cell(self) -> Any:
        """The optical frame (z forward, x right, y down) in the cell frame, shape (4, 4) (the design pose; the
        decision path uses the pose ``wsort calibrate --camera scene`` measured)."""
        import numpy as np

        eye, target, up = (np.asarray(v, dtype=float) for v in (self.eye, self.target, self.up))
        z = target - eye
        z /= np.linalg.norm(z)
        x = np.cross(z, up)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
        return T


@dataclass(frozen=True)
class CubeSpec:
    edge: float  # [m]
    mass: float  # [kg]
    lateral_friction: float
    rolling_friction: float
    spinning_friction: float


@dataclass(frozen=True)
class Limits:
    """Per-joint motion limits of the arm joints."""

    velocity: tuple[float, ...]  # [rad/s]
    acceleration: tuple[float, ...]  # [rad/s^2]


@dataclass(frozen=True)
class Cell:
    """The sorting cell (data/cell.yaml) with the robot that works in it (data/robots/<name>/).

    The cell frame: x forward, y left, z up, metres, table top z = 0; the robot's base stands where its
    robot.yaml says. ``limits``, ``camera`` and the capture pose come from the robot; ``with_limits``
    overrides the limits (``--vmax``/``--amax``), ``with_robot`` swaps the robot (``--robot``).
    """

    source: Path
    robot: RobotSpec
    table: Box2D
    table_thickness: float
    table_rgba: tuple[float, ...]
    recognition_area: Box2D
    colors: dict[str, tuple[float, ...]]
    pads: dict[str, Pad]
    pad_thickness: float
    pad_color_scale: float
    cube: CubeSpec
    points: dict[str, tuple[float, float]]
    limits: Limits
    sim_rate_hz: float
    solver_iterations: int  # physics solver iterations per step, arm moving free
    solver_iterations_gripping: int  # ... while the fingers close on or hold a cube
    default_robot: str = ""  # cell.yaml's ``robot``: the one ``--robot`` replaces (load_cell sets it)
    scene_camera: SceneCameraSpec | None = None  # the fixed camera that watches the table (None: the cell has none)

    @property
    def scene_calibration_name(self) -> str:
        """The file name of the scene camera's calibration to this cell's robot (made by the robot's arm):
        ``scene-calibration.yaml`` for the cell's default robot, ``scene-calibration-<robot>.yaml`` for another."""
        return ("scene-calibration.yaml" if self.robot.name == self.default_robot
                else f"scene-calibration-{self.robot.name}.yaml")
    kinds: dict[str, ObjectKind] = field(default_factory=dict)  # object kinds by name; ``cube`` is ``cube`` above
    containers: dict[str, Container] = field(default_factory=dict)  # containers a scenario may stand on the table

    def kind(self, name: str = "cube") -> ObjectKind:
        """The object kind ``name`` (``cube``: the cell's cube, also when the cell lists no kinds).

        Raises:
            UnknownNameError: The cell has no such kind.
        """
        if name in self.kinds:
            return self.kinds[name]
        if name == "cube":
            c = self.cube
            return ObjectKind("cube", "cube", c.edge, c.edge, c.mass, c.lateral_friction, c.rolling_friction,
                              c.spinning_friction)
        raise UnknownNameError("object kind", name, list(self.kinds) or ["cube"], self.source)

    @property
    def camera(self) -> CameraSpec:
        """The wrist camera's image size and field of view."""
        m = self.robot.wrist_camera
        return CameraSpec(m.width, m.height, m.hfov_deg, m.near, m.far)

    @property
    def tool(self) -> Any:
        """The robot's tool (:class:`~wsort.tools.TwoFingerGripper` or :class:`~wsort.tools.SuctionCup`)."""
        return self.robot.tool

    @property
    def footprint(self) -> Box2D | None:
        fp = self.robot.file.footprint
        return None if fp is None else Box2D(fp.x, fp.y)

    @property
    def calibration_name(self) -> str:
        """The file name of this cell's robot's default calibration: ``calibration.yaml`` for the cell's default
        robot, ``calibration-<robot>.yaml`` for another (each robot's capture pose needs its own)."""
        return "calibration.yaml" if self.robot.name == self.default_robot else f"calibration-{self.robot.name}.yaml"

    def with_robot(self, robot: str | Path | RobotSpec | None) -> Cell:
        """The same cell with another robot (by name, folder or spec; ``None``: unchanged), at its own limits."""
        import dataclasses

        from wsort.robots import load_robot

        if robot is None:
            return self
        spec = robot if isinstance(robot, RobotSpec) else load_robot(robot)
        return dataclasses.replace(self, robot=spec, limits=Limits(spec.velocity_limits(), spec.acceleration_limits()))

    def with_limits(self, velocity: float | Sequence[float] | None = None,
                    acceleration: float | Sequence[float] | None = None) -> Cell:
        """A copy with overridden arm limits (a scalar applies to every joint)."""
        import dataclasses

        n = self.robot.dof

        def expand(v: float | Sequence[float] | None, old: tuple[float, ...], name: str) -> tuple[float, ...]:
            if v is None:
                return old
            vals = (float(v),) * n if isinstance(v, (int, float)) else tuple(float(x) for x in v)
            if len(vals) != n or not all(x > 0 and math.isfinite(x) for x in vals):
                raise ArgumentError(name, f"{name} limits: expected one positive number or {n} comma-separated "
                                          f"ones (one per joint of {self.robot.name})")
            return vals

        limits = Limits(expand(velocity, self.limits.velocity, "velocity"),
                        expand(acceleration, self.limits.acceleration, "acceleration"))
        return dataclasses.replace(self, limits=limits)


class _Area(FileModel):
    """An axis-aligned rectangle: ``x`` and ``y`` extents [m], each ``[low, high]``."""

    x: Interval
    y: Interval

    def box(self) -> Box2D:
        return Box2D(self.x, self.y)


class _Table(_Area):
    """The table top: its extents [m], ``thickness`` [m] and colour (RGBA in [0, 1])."""

    thickness: NonNegative
    rgba: Rgba


class _Color(FileModel):
    """A cube and pad colour: linear RGBA in [0, 1] as rendered."""

    rgba: Rgba


class _Pad(FileModel):
    """A placement pad: ``center`` (x, y) [m] and ``size`` (along x, along y) [m]."""

    center: Vector2
    size: Size2


class _SceneCamera(FileModel):
    """The fixed scene camera: ``eye``, ``target`` [m] and ``up`` in the cell frame; the image ``width`` and
    ``height`` [px], ``hfov_deg`` [deg] and the clipping planes ``near``, ``far`` [m]."""

    eye: Vector3
    target: Vector3
    up: Vector3
    width: PositiveInteger
    height: PositiveInteger
    hfov_deg: float = Field(gt=1.0, lt=179.0, allow_inf_nan=False, strict=True)
    near: Positive
    far: Positive

    @model_validator(mode="after")
    def _a_pose(self) -> _SceneCamera:
        import numpy as np

        axis = np.subtract(self.target, self.eye)
        if float(np.linalg.norm(axis)) < 1e-3:
            raise KeyProblem("target", "must differ from eye (the camera looks from eye to target)")
        if float(np.linalg.norm(np.cross(axis / np.linalg.norm(axis), self.up))) < 1e-3:
            raise KeyProblem("up", "must not be parallel to the viewing direction (target - eye)")
        if not self.far > self.near:
            raise KeyProblem("far", f"must be beyond near ({self.near} m)")
        return self


class _Cube(FileModel):
    """The cubes: ``edge`` [m], ``mass`` [kg] and PyBullet's friction coefficients."""

    edge: float = Field(ge=MIN_CUBE_EDGE, allow_inf_nan=False, strict=True)
    mass: float = Field(ge=MIN_CUBE_MASS, allow_inf_nan=False, strict=True)
    lateral_friction: NonNegative
    rolling_friction: NonNegative
    spinning_friction: NonNegative


class _Simulation(FileModel):
    """Physics: the step rate [Hz] and the constraint-solver iterations per step (free, and gripping)."""

    rate_hz: float = Field(ge=MIN_SIM_RATE_HZ, allow_inf_nan=False, strict=True)
    solver_iterations: PositiveInteger = DEFAULT_SOLVER_ITERATIONS
    solver_iterations_gripping: PositiveInteger = DEFAULT_SOLVER_ITERATIONS_GRIPPING


class CellFile(FileModel):
    """The contents of a cell.yaml (version 1); lengths in metres in the cell frame."""

    version: Version1 = CELL_FILE_VERSION
    robot: Name
    table: _Table
    recognition_area: _Area
    colors: dict[Name, _Color] = Field(min_length=1)
    pads: dict[Name, _Pad]
    pad_thickness: NonNegative
    pad_color_scale: Fraction = DEFAULT_PAD_COLOR_SCALE
    cube: _Cube
    points: dict[Name, Vector2]
    simulation: _Simulation
    scene_camera: _SceneCamera | None = None
    objects: dict[Name, ObjectKindModel] = Field(default_factory=dict)
    containers: dict[Name, ContainerModel] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _pads_have_colors(self) -> CellFile:
        for name in self.pads:
            if name not in self.colors:
                raise KeyProblem(f"pads.{name}", f"pad colour {name!r} is not in colors ({', '.join(self.colors)})")
        for name, kind in self.objects.items():
            if name == "cube":
                raise KeyProblem("objects.cube", "the kind 'cube' is the cube: block; give this kind another name")
            if kind.color is not None and kind.color not in self.colors:
                raise KeyProblem(f"objects.{name}.color",
                                 f"{kind.color!r} is not in colors ({', '.join(self.colors)})")
        return self


def load_cell(path: str | Path | None = None, robot: str | Path | None = None) -> Cell:
    """Load the cell description (default: data/cell.yaml) with its robot (default: the cell's ``robot``).

    Raises:
        ConfigError: The cell file is missing or invalid, or names a robot that is not installed (file and key
            named); the robot's robot.yaml is invalid.
        UnknownNameError: ``robot`` (given here, not by the file) is not an installed robot or a robot folder.
    """
    from wsort.robots import load_robot

    path = Path(path) if path is not None else data_path("cell.yaml")
    f = load_model(path, CellFile)
    if robot is None:
        try:
            spec = load_robot(f.robot)
        except UnknownNameError as exc:
            raise ConfigError(path, "robot", str(exc)) from None
    else:
        spec = load_robot(robot)
    pads = {name: Pad(name, Box2D((p.center[0] - p.size[0] / 2, p.center[0] + p.size[0] / 2),
                                  (p.center[1] - p.size[1] / 2, p.center[1] + p.size[1] / 2)))
            for name, p in f.pads.items()}
    c, sim, sc = f.cube, f.simulation, f.scene_camera
    scene = None if sc is None else SceneCameraSpec(
        (sc.eye[0], sc.eye[1], sc.eye[2]), (sc.target[0], sc.target[1], sc.target[2]), (sc.up[0], sc.up[1], sc.up[2]),
        CameraSpec(sc.width, sc.height, sc.hfov_deg, sc.near, sc.far))
    return Cell(
        source=path, robot=spec, table=f.table.box(), table_thickness=f.table.thickness, table_rgba=f.table.rgba,
        recognition_area=f.recognition_area.box(), colors={name: col.rgba for name, col in f.colors.items()},
        pads=pads, pad_thickness=f.pad_thickness, pad_color_scale=f.pad_color_scale,
        cube=CubeSpec(c.edge, c.mass, c.lateral_friction, c.rolling_friction, c.spinning_friction),
        points={name: (xy[0], xy[1]) for name, xy in f.points.items()},
        limits=Limits(spec.velocity_limits(), spec.acceleration_limits()),
        sim_rate_hz=sim.rate_hz, solver_iterations=sim.solver_iterations,
        solver_iterations_gripping=sim.solver_iterations_gripping, default_robot=f.robot, scene_camera=scene,
        kinds=_kinds(f), containers={name: m.container(name) for name, m in f.containers.items()},
    )


def _kinds(f: CellFile) -> dict[str, ObjectKind]:
    """The cell's object kinds: ``cube`` (the cube: block) first, then ``objects:`` in file order."""
    c = f.cube
    cube = ObjectKind("cube", "cube", c.edge, c.edge, c.mass, c.lateral_friction, c.rolling_friction,
                      c.spinning_friction)
    return {"cube": cube, **{name: m.kind(name) for name, m in f.objects.items()}}


__all__ = ["CELL_FILE_VERSION", "Box2D", "CameraSpec", "Cell", "CellFile", "CubeSpec", "Limits", "Pad", "SceneCameraSpec",
           "load_cell"]
