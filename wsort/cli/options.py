"""Options shared by several commands (the simulated cell's set-up), and the checks they share."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from wsort.errors import InputError

if TYPE_CHECKING:
    from wsort.config import Cell

SEED_MAX = 2**31 - 1  # seeds are 0..2^31-1 everywhere (as bench --seeds): numpy and PyBullet take them all
MAX_NOISE = 255.0  # [grey levels] a standard deviation beyond the 8-bit range is no image at all


def _finite_noise(value: float) -> float:
    if not math.isfinite(value) or not 0.0 <= value <= MAX_NOISE:
        raise typer.BadParameter(f"expected a standard deviation in [0, {MAX_NOISE:g}] grey levels, got {value}")
    return value


Scenario = Annotated[str, typer.Option("--scenario", "-s", help="Scenario from data/scenarios.yaml (ABC, BCD, E, random).")]
Seed = Annotated[int, typer.Option("--seed", min=0, max=SEED_MAX, help="Seed of random scenarios and image noise, 0..2^31-1.")]
Lighting = Annotated[str, typer.Option("--lighting", "-l", help="Lighting preset from data/lighting.yaml (neutral, warm, cold, dim).")]
Cubes = Annotated[int | None, typer.Option("--cubes", min=1, help="Cube count of a random scenario.")]
Distortion = Annotated[str, typer.Option("--distortion", help="Radial lens distortion k1,k2 of the simulated camera.")]
Noise = Annotated[float, typer.Option("--noise", callback=_finite_noise, help="Gaussian pixel noise, standard deviation in grey levels (0-255).")]
CellFile = Annotated[Path | None, typer.Option("--cell", help="Cell description (default: data/cell.yaml).")]
Robot = Annotated[str | None, typer.Option("--robot", "-r", help="Robot: a folder name under data/robots (wsort robots lists them) or a path to one (default: the cell's).")]

MAX_DISTORTION = 1.0  # |k1|, |k2| beyond this fold the image over itself inside the frame


def parse_distortion(text: str) -> tuple[float, float]:
    """``--distortion k1,k2``: two finite numbers of at most :data:`MAX_DISTORTION` in magnitude."""
    from wsort.config import parse_float_list

    k = parse_float_list(text, "--distortion", 2)
    if not all(math.isfinite(v) and abs(v) <= MAX_DISTORTION for v in k):
        raise InputError(f"--distortion: expected two finite numbers k1,k2 within [-{MAX_DISTORTION:g}, "
                         f"{MAX_DISTORTION:g}], got {text!r}")
    return k[0], k[1]


def check_cubes(cell: Cell, scenario: str, cubes: int | None) -> None:
    """``--cubes`` is the count of the random scenario: refused with a fixed one, which places its own cubes."""
    from wsort.config import get_scenario

    if cubes is None or scenario == "all":
        return
    if get_scenario(cell, scenario).mode != "random":
        raise InputError(f"--cubes: only a random scenario takes a cube count; {scenario} places its own cubes")
