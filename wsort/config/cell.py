"""The sorting cell (data/cell.yaml): table, recognition area, colours, pads, objects, simulation settings."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wsort.config.node import Node
from wsort.resources import data_path
from wsort.robots.spec import RobotSpec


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
    default_robot: str = "wx250s"  # cell.yaml's ``robot``: the one ``--robot`` replaces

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
                from wsort.errors import InputError
                raise InputError(f"--{name}: expected one positive number or {n} comma-separated ones")
            return vals

        limits = Limits(expand(velocity, self.limits.velocity, "vmax"),
                        expand(acceleration, self.limits.acceleration, "amax"))
        return dataclasses.replace(self, limits=limits)


def _box(n: Node, key: str) -> Box2D:
    b = n.node(key)
    return Box2D(b.interval("x"), b.interval("y"))


def load_cell(path: str | Path | None = None, robot: str | Path | None = None) -> Cell:
    """Load the cell description (default: data/cell.yaml) with its robot (default: the cell's ``robot``)."""
    from wsort.robots import load_robot

    path = Path(path) if path is not None else data_path("cell.yaml")
    n = Node.load(path)
    n.version()
    spec = load_robot(robot if robot is not None else n.str("robot"))
    colors: dict[str, tuple[float, ...]] = {}
    cn = n.node("colors")
    for name in cn.keys():
        colors[name] = cn.node(name).vec("rgba", 4)
    pads: dict[str, Pad] = {}
    pn = n.node("pads")
    for name in pn.keys():
        if name not in colors:
            raise pn.error(name, f"pad colour {name!r} is not in colors ({', '.join(colors)})")
        p = pn.node(name)
        (cx, cy), (sx, sy) = p.vec("center", 2), p.vec("size", 2)
        pads[name] = Pad(name, Box2D((cx - sx / 2, cx + sx / 2), (cy - sy / 2, cy + sy / 2)))
    points = {}
    ptn = n.node("points")
    for name in ptn.keys():
        x, y = ptn.vec(name, 2)
        points[name] = (x, y)
    cube = n.node("cube")
    sim = n.node("simulation")
    return Cell(
        source=path, robot=spec, table=_box(n, "table"), table_thickness=n.node("table").float("thickness", lo=0),
        table_rgba=n.node("table").vec("rgba", 4),
        recognition_area=_box(n, "recognition_area"), colors=colors, pads=pads,
        pad_thickness=n.float("pad_thickness", lo=0), pad_color_scale=n.float("pad_color_scale", 1.0, lo=0, hi=1),
        cube=CubeSpec(cube.float("edge", lo=0.001), cube.float("mass", lo=1e-5), cube.float("lateral_friction", lo=0),
                      cube.float("rolling_friction", lo=0), cube.float("spinning_friction", lo=0)),
        points=points, limits=Limits(spec.velocity_limits(), spec.acceleration_limits()),
        sim_rate_hz=sim.float("rate_hz", lo=60), solver_iterations=sim.int("solver_iterations", 50, lo=1),
        solver_iterations_gripping=sim.int("solver_iterations_gripping", 500, lo=1), default_robot=n.str("robot"),
    )
