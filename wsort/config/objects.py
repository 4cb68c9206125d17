"""Object kinds and containers as data (``objects:`` and ``containers:`` of data/cell.yaml).

An object kind has a shape (``cube``, ``ball``, ``cylinder``), a size, a mass, friction and optionally a colour;
the cell's ``cube:`` block is always the kind named ``cube``. A container is a box with walls standing on the
table (a pile's container, a target bin), named so scenarios can stand it on the table::

    objects:
      ball: {shape: ball, diameter: 0.06, mass: 0.02, lateral_friction: 0.8}
      can:  {shape: cylinder, diameter: 0.03, height: 0.04, mass: 0.015, color: red}
    containers:
      pile: {center: [0.22, 0.0], size: [0.23, 0.38], wall_height: 0.04}

Sizes are in metres, masses in kilograms; a container's ``size`` is its inner extent along x, y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from pydantic import Field, model_validator

from wsort.config.fields import Name, NonNegative, Size2, Vector2
from wsort.config.validate import FileModel, KeyProblem

SHAPES = ("cube", "ball", "cylinder")
MIN_OBJECT_SIZE = 0.001  # [m]: below a millimetre PyBullet's contacts are meaningless
MIN_OBJECT_MASS = 1e-5  # [kg]: lighter bodies make the solver unstable
DEFAULT_WALL_HEIGHT = 0.04  # [m] a container's walls: above a 60 mm ball's centre, so a ball cannot roll over
DEFAULT_WALL_THICKNESS = 0.005  # [m]
DEFAULT_LATERAL_FRICTION = 0.8
DEFAULT_ROLLING_FRICTION = 0.001  # a ball on a table comes to rest instead of rolling for ever
DEFAULT_SPINNING_FRICTION = 0.001


@dataclass(frozen=True)
class ObjectKind:
    """One kind of object the cell sorts.

    Attributes:
        name: The kind's name (``cube`` is the cell's ``cube:`` block).
        shape: ``cube``, ``ball`` or ``cylinder`` (upright).
        size: Edge of a cube, diameter of a ball or cylinder [m].
        height: Height when it stands on the table [m] (a cube's edge, a ball's diameter, a cylinder's height).
        mass: [kg].
        color: The colour every object of the kind has (``None``: the scenario says).
    """

    name: str
    shape: str
    size: float
    height: float
    mass: float
    lateral_friction: float
    rolling_friction: float
    spinning_friction: float
    color: str | None = None

    @property
    def radius(self) -> float:
        """Half the size [m]: a ball's or cylinder's radius, half a cube's edge."""
        return self.size / 2

    @property
    def footprint_radius(self) -> float:
        """Radius of the circle that bounds it seen from above [m] (a cube's half diagonal)."""
        return self.size * math.sqrt(2) / 2 if self.shape == "cube" else self.size / 2

    @property
    def box(self) -> tuple[float, float, float]:
        """The axis-aligned box that bounds it upright (x, y, z) [m]: planning models every kind as this box."""
        return (self.size, self.size, self.height)


@dataclass(frozen=True)
class Container:
    """A box with walls on the table: inner extent ``area`` (cell frame [m]), walls of ``wall_height`` [m]."""

    name: str
    center: tuple[float, float]
    size: tuple[float, float]
    wall_height: float
    wall_thickness: float

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) [m] is inside the walls, at least ``margin`` [m] from each."""
        return (abs(x - self.center[0]) <= self.size[0] / 2 - margin
                and abs(y - self.center[1]) <= self.size[1] / 2 - margin)

    def walls(self) -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
        """The four walls as boxes: (centre (x, y, z) [m], size (x, y, z) [m]); the floor is the table."""
        (cx, cy), (sx, sy), h, t = self.center, self.size, self.wall_height, self.wall_thickness
        return [((cx + s * (sx + t) / 2, cy, h / 2), (t, sy + 2 * t, h)) for s in (-1, 1)] + \
               [((cx, cy + s * (sy + t) / 2, h / 2), (sx + 2 * t, t, h)) for s in (-1, 1)]


class ObjectKindModel(FileModel):
    """One entry of ``objects:``: ``shape``, ``diameter`` (ball, cylinder) or ``edge`` (cube) [m], ``height`` [m]
    (a cylinder's), ``mass`` [kg], friction, optional ``color``."""

    shape: Literal["cube", "ball", "cylinder"]
    edge: float | None = Field(None, ge=MIN_OBJECT_SIZE, allow_inf_nan=False, strict=True)
    diameter: float | None = Field(None, ge=MIN_OBJECT_SIZE, allow_inf_nan=False, strict=True)
    height: float | None = Field(None, ge=MIN_OBJECT_SIZE, allow_inf_nan=False, strict=True)
    mass: float = Field(ge=MIN_OBJECT_MASS, allow_inf_nan=False, strict=True)
    lateral_friction: NonNegative = DEFAULT_LATERAL_FRICTION
    rolling_friction: NonNegative = DEFAULT_ROLLING_FRICTION
    spinning_friction: NonNegative = DEFAULT_SPINNING_FRICTION
    color: Name | None = None

    @model_validator(mode="after")
    def _size_of_shape(self) -> ObjectKindModel:
        need = "edge" if self.shape == "cube" else "diameter"
        other = "diameter" if self.shape == "cube" else "edge"
        if getattr(self, need) is None:
            raise KeyProblem(need, f"missing: a {self.shape} gives its {need} [m]")
        if getattr(self, other) is not None:
            raise KeyProblem(other, f"a {self.shape} gives its {need}, not its {other}")
        if self.shape == "cylinder" and self.height is None:
            raise KeyProblem("height", "missing: a cylinder gives its height [m]")
        if self.shape != "cylinder" and self.height is not None:
            raise KeyProblem("height", f"only for a cylinder (a {self.shape}'s height is its {need})")
        return self

    def kind(self, name: str) -> ObjectKind:
        size = float(self.edge if self.shape == "cube" else self.diameter)  # type: ignore[arg-type]
        height = float(self.height) if self.height is not None else size
        return ObjectKind(name, self.shape, size, height, self.mass, self.lateral_friction, self.rolling_friction,
                          self.spinning_friction, self.color)


class ContainerModel(FileModel):
    """One entry of ``containers:``: inner ``center`` (x, y) and ``size`` (along x, y) [m], ``wall_height`` and
    ``wall_thickness`` [m]."""

    center: Vector2
    size: Size2
    wall_height: float = Field(DEFAULT_WALL_HEIGHT, gt=0, allow_inf_nan=False, strict=True)
    wall_thickness: float = Field(DEFAULT_WALL_THICKNESS, gt=0, allow_inf_nan=False, strict=True)

    def container(self, name: str) -> Container:
        return Container(name, (self.center[0], self.center[1]), (self.size[0], self.size[1]), self.wall_height,
                         self.wall_thickness)


def kind_for(kinds: dict[str, ObjectKind], shape: str, size_m: float | None = None) -> ObjectKind | None:
    """The kind of ``shape`` whose size is nearest ``size_m`` [m] (``None``: the first of that shape), or ``None``
    when the cell has no kind of that shape."""
    of_shape = [k for k in kinds.values() if k.shape == shape]
    if not of_shape:
        return None
    if size_m is None:
        return of_shape[0]
    return min(of_shape, key=lambda k: abs(k.size - size_m))


__all__ = ["SHAPES", "Container", "ContainerModel", "ObjectKind", "ObjectKindModel", "kind_for"]
