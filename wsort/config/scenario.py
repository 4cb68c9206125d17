"""Scenarios (data/scenarios.yaml): where the objects of a task are placed, and which containers stand on the table.

Modes: ``all`` and ``sequential`` place a list of objects; ``random`` draws ``count`` of them apart; ``pile``
drops ``count`` objects into a container (or the recognition area) from above, in physics, so they touch and
some rest on others. An object names its ``kind`` (a kind of the cell, default ``cube``). ``robots:`` gives a
robot its own values of a scenario's keys (the iiwa's pile is of 60 mm balls in a container, the wx250s's of
2 cm cubes in its recognition area).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from pydantic import ValidationInfo, field_validator, model_validator

from wsort.config.fields import Interval, Name, NonNegative, Number, PositiveInteger, Text, Vector2, Version1
from wsort.config.validate import FileModel, KeyProblem, load_model
from wsort.errors import UnknownNameError
from wsort.resources import data_path

if TYPE_CHECKING:
    from wsort.config.cell import Cell


@dataclass(frozen=True)
class CubePlacement:
    """An object to place: colour, table position [m], yaw [rad], its kind, and the height [m] of its centre
    when dropped (``None``: resting on the table)."""

    color: str
    x: float
    y: float
    yaw: float = 0.0
    kind: str = "cube"
    z: float | None = None


SCENARIO_MODES = ("all", "sequential", "random", "teach", "pile")
SCENARIOS_FILE_VERSION = 1
DEFAULT_COUNT = 3  # cubes of a random scenario
DEFAULT_MIN_GAP = 0.015  # [m] between the bounding circles of random cubes
DEFAULT_BORDER = 0.02  # [m] kept clear inside the recognition area's edge
DEFAULT_CONTAINER_SIZE = (0.07, 0.12)  # [m] a teaching scene's containers: each side drawn from this range
DEFAULT_DROP_HEIGHT = 0.02  # [m] between dropped objects (pile), and above the walls or table for the first


@dataclass(frozen=True)
class Scenario:
    """A cube placement scenario (data/scenarios.yaml)."""

    name: str
    description: str
    mode: str  # "all" | "sequential" | "random"
    cubes: tuple[CubePlacement, ...] = ()
    count: int = DEFAULT_COUNT
    colors: tuple[str, ...] = ()
    min_gap: float = DEFAULT_MIN_GAP  # [m]
    border: float = DEFAULT_BORDER  # [m]
    unknown: tuple[str, ...] = ()  # teach: colours never taught, one cube each in the sorting scene after teaching
    container_size: tuple[float, float] = DEFAULT_CONTAINER_SIZE  # teach: [m] range of each container side
    kinds: tuple[str, ...] = ("cube",)  # random and pile: the kinds drawn
    containers: tuple[str, ...] = ()  # the cell's containers standing on the table
    container: str | None = None  # pile: the container the objects drop into (None: the recognition area)
    drop_height: float = DEFAULT_DROP_HEIGHT  # [m]


def _known(info: ValidationInfo, what: str) -> tuple[str, ...] | None:
    """The cell's colours or points from the validation context (``None``: validated without a cell)."""
    ctx = info.context or {}
    return tuple(ctx[what]) if what in ctx else None


class _Cube(FileModel):
    """One cube of a fixed scenario: its colour, and a named point of the cell (``at``) or a position
    (``xy`` [m]); ``yaw_deg`` [deg]."""

    color: Name
    at: Name | None = None
    xy: Vector2 | None = None
    yaw_deg: Number = 0.0
    kind: Name = "cube"

    @field_validator("kind")
    @classmethod
    def _kind_known(cls, v: str, info: ValidationInfo) -> str:
        return _check_kind(v, info)

    @field_validator("color")
    @classmethod
    def _color_known(cls, v: str, info: ValidationInfo) -> str:
        colors = _known(info, "colors")
        if colors is not None and v not in colors:
            raise ValueError(f"{v!r} is not one of the cell's colours: {', '.join(colors)}")
        return v

    @field_validator("at")
    @classmethod
    def _point_known(cls, v: str | None, info: ValidationInfo) -> str | None:
        points = _known(info, "points")
        if v is not None and points is not None and v not in points:
            raise ValueError(f"{v!r} is not one of the cell's points: {', '.join(points)}")
        return v

    @model_validator(mode="after")
    def _one_place(self) -> _Cube:
        if self.at is not None and self.xy is not None:
            raise KeyProblem("xy", "give either at (a named point of the cell) or xy (x, y [m]), not both")
        if self.at is None and self.xy is None:
            raise KeyProblem("at", "missing: give at (a named point of the cell) or xy (x, y [m])")
        return self


def _check_kind(v: str, info: ValidationInfo) -> str:
    kinds = _known(info, "kinds")
    if kinds is not None and v not in kinds:
        raise ValueError(f"{v!r} is not one of the cell's object kinds: {', '.join(kinds)}")
    return v


def _check_containers(v: tuple[str, ...] | None, info: ValidationInfo) -> tuple[str, ...] | None:
    known = _known(info, "containers")
    for name in v or ():
        if known is not None and name not in known:
            raise ValueError(f"{name!r} is not one of the cell's containers: {', '.join(known) or 'none'}")
    return v


class _RobotValues(FileModel):
    """A robot's own values of a scenario's keys (``robots: {<robot>: {...}}``)."""

    count: PositiveInteger | None = None
    colors: tuple[Name, ...] | None = None
    kinds: tuple[Name, ...] | None = None
    containers: tuple[Name, ...] | None = None
    container: Name | None = None

    @field_validator("kinds")
    @classmethod
    def _kinds_known(cls, v: tuple[str, ...] | None, info: ValidationInfo) -> tuple[str, ...] | None:
        for k in v or ():
            _check_kind(k, info)
        return v

    @field_validator("containers")
    @classmethod
    def _containers_known(cls, v: tuple[str, ...] | None, info: ValidationInfo) -> tuple[str, ...] | None:
        return _check_containers(v, info)

    @field_validator("container")
    @classmethod
    def _container_known(cls, v: str | None, info: ValidationInfo) -> str | None:
        _check_containers((v,) if v else None, info)
        return v


class _Scenario(FileModel):
    """One scenario: ``mode`` all or sequential with ``cubes``; random with ``count``, ``colors``, ``kinds``,
    ``min_gap`` [m] and ``border`` [m]; pile with ``count``, ``colors``, ``kinds``, ``container`` and
    ``drop_height`` [m]; teach with ``colors`` (taught, one container each), ``unknown`` (never taught),
    ``container_size`` [m], ``min_gap`` and ``border``. Any mode: ``containers`` (names of the cell's) standing
    on the table, ``robots``."""

    description: Text = ""
    mode: Literal["all", "sequential", "random", "teach", "pile"]
    cubes: tuple[_Cube, ...] | None = None
    count: PositiveInteger = DEFAULT_COUNT
    colors: tuple[Name, ...] | None = None
    min_gap: NonNegative = DEFAULT_MIN_GAP
    border: NonNegative = DEFAULT_BORDER
    unknown: tuple[Name, ...] = ()
    container_size: Interval = DEFAULT_CONTAINER_SIZE
    kinds: tuple[Name, ...] | None = None
    containers: tuple[Name, ...] = ()
    container: Name | None = None
    drop_height: NonNegative = DEFAULT_DROP_HEIGHT
    robots: dict[Name, _RobotValues] = {}

    @field_validator("kinds")
    @classmethod
    def _kinds_known(cls, v: tuple[str, ...] | None, info: ValidationInfo) -> tuple[str, ...] | None:
        for k in v or ():
            _check_kind(k, info)
        return v

    @field_validator("containers")
    @classmethod
    def _containers_known(cls, v: tuple[str, ...], info: ValidationInfo) -> tuple[str, ...]:
        return _check_containers(v, info) or ()

    @field_validator("container")
    @classmethod
    def _container_known(cls, v: str | None, info: ValidationInfo) -> str | None:
        _check_containers((v,) if v else None, info)
        return v

    @field_validator("colors", "unknown")
    @classmethod
    def _colors_known(cls, v: tuple[str, ...] | None, info: ValidationInfo) -> tuple[str, ...] | None:
        colors = _known(info, "colors")
        for col in v or ():
            if colors is not None and col not in colors:
                raise ValueError(f"{col!r} is not one of the cell's colours: {', '.join(colors)}")
        return v

    @model_validator(mode="after")
    def _keys_of_mode(self) -> _Scenario:
        random_only = ("count", "colors", "min_gap", "border", "kinds")
        teach_only = ("unknown", "container_size")
        if self.mode != "teach":
            for key in teach_only:
                if key in self.model_fields_set:
                    raise KeyProblem(key, f"only for mode teach (not mode {self.mode})")
        if self.mode != "pile":
            for key in ("container", "drop_height"):
                if key in self.model_fields_set:
                    raise KeyProblem(key, f"only for mode pile (mode {self.mode} does not drop objects)")
        if self.mode == "pile":
            for key in ("min_gap", "border"):
                if key in self.model_fields_set:
                    raise KeyProblem(key, "only for mode random (a pile's objects touch)")
        if self.mode == "teach":
            if "cubes" in self.model_fields_set or "count" in self.model_fields_set:
                key = "cubes" if "cubes" in self.model_fields_set else "count"
                raise KeyProblem(key, "not for mode teach (one object per colour is demonstrated, then sorted)")
        elif self.mode in ("random", "pile"):
            if "cubes" in self.model_fields_set:
                raise KeyProblem("cubes", f"only for mode all or sequential (a {self.mode} scenario has count "
                                 "and colors)")
        else:
            if self.cubes is None:
                raise KeyProblem("cubes", f"missing (mode {self.mode} places a list of cubes)")
            for key in random_only:
                if key in self.model_fields_set:
                    raise KeyProblem(key, f"only for mode random (mode {self.mode} places its list of cubes)")
            if "robots" in self.model_fields_set:
                raise KeyProblem("robots", "only for mode random or pile")
        return self


class ScenariosFile(FileModel):
    """The contents of a scenarios.yaml (version 1): the scenarios by name."""

    version: Version1 = SCENARIOS_FILE_VERSION
    scenarios: dict[Name, _Scenario]


def load_scenarios(cell: Cell, path: str | Path | None = None) -> dict[str, Scenario]:
    """The scenarios of a file (default: data/scenarios.yaml), their colours and points checked against ``cell``.

    Raises:
        ConfigError: The file is missing or invalid, or names a colour or point the cell does not have.
    """
    path = Path(path) if path is not None else data_path("scenarios.yaml")
    context = {"colors": tuple(cell.colors), "points": tuple(cell.points), "kinds": tuple(cell.kinds or ("cube",)),
               "containers": tuple(cell.containers)}
    f = load_model(path, ScenariosFile, context=context)
    out: dict[str, Scenario] = {}
    for name, s in f.scenarios.items():
        cubes = []
        for c in s.cubes or ():
            x, y = cell.points[c.at] if c.at is not None else (c.xy or (0.0, 0.0))[:2]
            cubes.append(CubePlacement(c.color, x, y, math.radians(c.yaw_deg), c.kind))
        mine = s.robots.get(cell.robot.name)
        count = mine.count if mine is not None and mine.count is not None else s.count
        colors_of = mine.colors if mine is not None and mine.colors is not None else s.colors
        kinds = mine.kinds if mine is not None and mine.kinds is not None else s.kinds
        containers = mine.containers if mine is not None and mine.containers is not None else s.containers
        container = mine.container if mine is not None and mine.container is not None else s.container
        drawn = s.mode in ("random", "pile", "teach")
        colors = (colors_of if colors_of is not None else tuple(cell.colors)) if drawn else ()
        out[name] = Scenario(name=name, description=s.description, mode=s.mode, cubes=tuple(cubes), count=count,
                             colors=colors, min_gap=s.min_gap, border=s.border, kinds=tuple(kinds or ("cube",)),
                             containers=tuple(containers), container=container, drop_height=s.drop_height,
                             unknown=tuple(s.unknown), container_size=(s.container_size[0], s.container_size[1]))
    return out


def get_scenario(cell: Cell, name: str, path: str | Path | None = None) -> Scenario:
    """The scenario ``name`` of a file (default: data/scenarios.yaml).

    Raises:
        ConfigError: The file is invalid.
        UnknownNameError: The file has no scenario ``name`` (the message lists the file's scenarios).
    """
    path = Path(path) if path is not None else data_path("scenarios.yaml")
    scenarios = load_scenarios(cell, path)
    if name not in scenarios:
        raise UnknownNameError("scenario", name, list(scenarios), path)
    return scenarios[name]


__all__ = ["SCENARIO_MODES", "CubePlacement", "Scenario", "ScenariosFile", "get_scenario", "load_scenarios"]
