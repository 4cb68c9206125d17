"""Scenarios (data/scenarios.yaml): where the cubes of a task are placed."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from wsort.config.node import Node
from wsort.resources import data_path

if TYPE_CHECKING:
    from wsort.config.cell import Cell


@dataclass(frozen=True)
class CubePlacement:
    """A cube to place: colour, table position [m], yaw [rad]."""

    color: str
    x: float
    y: float
    yaw: float = 0.0


@dataclass(frozen=True)
class Scenario:
    """A cube placement scenario (data/scenarios.yaml)."""

    name: str
    description: str
    mode: str  # "all" | "sequential" | "random"
    cubes: tuple[CubePlacement, ...] = ()
    count: int = 3
    colors: tuple[str, ...] = ()
    min_gap: float = 0.015  # [m]
    border: float = 0.02  # [m]


SCENARIO_MODES = ("all", "sequential", "random")


def load_scenarios(cell: Cell, path: str | Path | None = None) -> dict[str, Scenario]:
    path = Path(path) if path is not None else data_path("scenarios.yaml")
    n = Node.load(path)
    n.version()
    out: dict[str, Scenario] = {}
    sn = n.node("scenarios")
    for name in sn.keys():
        s = sn.node(name)
        mode = s.str("mode", choices=SCENARIO_MODES)
        cubes = []
        if mode != "random":
            for c in s.nodes("cubes"):
                color = c.str("color", choices=tuple(cell.colors))
                if c.has("at"):
                    at = c.str("at", choices=tuple(cell.points))
                    x, y = cell.points[at]
                else:
                    x, y = c.vec("xy", 2)
                cubes.append(CubePlacement(color, x, y, math.radians(c.float("yaw_deg", 0.0))))
        colors = s.strs("colors", tuple(cell.colors)) if mode == "random" else ()
        for i, col in enumerate(colors):
            if col not in cell.colors:
                raise s.error(f"colors[{i}]", f"{col!r} is not one of: {', '.join(cell.colors)}")
        out[name] = Scenario(name=name, description=s.str("description", ""), mode=mode, cubes=tuple(cubes),
                             count=s.int("count", 3, lo=1), colors=colors,
                             min_gap=s.float("min_gap", 0.015, lo=0), border=s.float("border", 0.02, lo=0))
    return out


def get_scenario(cell: Cell, name: str) -> Scenario:
    from wsort.errors import InputError

    scenarios = load_scenarios(cell)
    if name not in scenarios:
        raise InputError(f"--scenario: unknown scenario {name!r}; known: {', '.join(scenarios)}")
    return scenarios[name]


