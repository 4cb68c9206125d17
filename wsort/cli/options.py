"""Options shared by several commands (the simulated cell's set-up)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

Scenario = Annotated[str, typer.Option("--scenario", "-s", help="Scenario from data/scenarios.yaml (ABC, BCD, E, random).")]
Seed = Annotated[int, typer.Option("--seed", help="Seed of random scenarios and image noise.")]
Lighting = Annotated[str, typer.Option("--lighting", "-l", help="Lighting preset from data/lighting.yaml (neutral, warm, cold, dim).")]
Cubes = Annotated[int | None, typer.Option("--cubes", min=1, help="Cube count of a random scenario.")]
Distortion = Annotated[str, typer.Option("--distortion", help="Radial lens distortion k1,k2 of the simulated camera.")]
Noise = Annotated[float, typer.Option("--noise", min=0.0, help="Gaussian pixel noise, standard deviation in grey levels.")]
CellFile = Annotated[Path | None, typer.Option("--cell", help="Cell description (default: data/cell.yaml).")]
Robot = Annotated[str | None, typer.Option("--robot", "-r", help="Robot: a folder name under data/robots (wsort robots lists them) or a path to one (default: the cell's, wx250s).")]
