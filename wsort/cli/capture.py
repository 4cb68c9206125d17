"""``wsort capture``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import (
    CellFile,
    Cubes,
    Distortion,
    Lighting,
    Noise,
    Robot,
    Scenario,
    Seed,
    check_cubes,
    parse_distortion,
)


@app.command()
def capture(
    scenario: Scenario = "ABC",
    seed: Seed = 0,
    lighting: Lighting = "neutral",
    cubes: Cubes = None,
    distortion: Distortion = "0,0",
    noise: Noise = 0.0,
    camera: Annotated[str | None, typer.Option("--camera", help="Read from a real camera index N or a video/image file instead.")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="PNG to write; the sidecar YAML goes beside it.")] = Path("capture.png"),
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Move the arm to the capture pose and take a wrist-camera image (PNG + sidecar YAML)."""
    from wsort.cell.device import capture_device
    from wsort.config import check_outputs, check_sidecar_target, load_cell, sidecar_of
    from wsort.errors import InputError
    from wsort.sim.capture import capture_sim

    cell = load_cell(cell_file, robot)
    k = parse_distortion(distortion)
    if out.suffix.lower() != ".png":
        raise InputError(f"--out: expected a .png path, got {out}")
    camera_file = Path(camera) if camera is not None and not camera.isdigit() else None
    check_outputs({"--out": out, "--out (sidecar)": sidecar_of(out)}, {"--camera": camera_file, "--cell": cell_file})
    check_sidecar_target("--out", sidecar_of(out))
    if camera is not None:
        frame = capture_device(cell, camera)
    else:
        check_cubes(cell, scenario, cubes)
        frame = capture_sim(cell, scenario, seed, lighting, cubes, k, noise)
    png, side = frame.save(out)
    console.print(f"wrote [bold]{png}[/] and [bold]{side}[/] ({frame.camera.width}x{frame.camera.height}, {frame.source})")
    if frame.truth:
        t = Table(title=f"ground truth: scenario {frame.scenario}, seed {frame.seed}, {frame.lighting} light")
        for col in ("colour", "x \\[m]", "y \\[m]", "yaw \\[deg]", "pixel (u, v)"):
            t.add_column(col, justify="right")
        assert frame.T_camera_to_base is not None
        for c in frame.truth:
            uv = frame.camera.project(np.array(c.position) + [0, 0, 0], frame.T_camera_to_base, distort=True)[0]
            t.add_row(c.color, f"{c.position[0]:.4f}", f"{c.position[1]:.4f}", f"{math.degrees(c.yaw):.1f}",
                      f"({uv[0]:.1f}, {uv[1]:.1f})")
        console.print(t)
