"""``wsort calibrate``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Distortion, Lighting, Noise, Robot, Seed, parse_distortion


@app.command()
def calibrate(
    points: Annotated[int, typer.Option("--points", "-n", min=2, help="Calibration points spread over the recognition area.")] = 5,
    method: Annotated[str, typer.Option("--method", "-m", help="Model to save: homography (default, exact for a pinhole camera), affine or regression (the course's).")] = "homography",
    lighting: Lighting = "neutral",
    seed: Seed = 0,
    distortion: Distortion = "0,0",
    noise: Noise = 0.0,
    undistort: Annotated[bool, typer.Option("--undistort/--no-undistort", help="Undistort detections with the known intrinsics before fitting.")] = True,
    holdout: Annotated[int, typer.Option("--holdout", min=1, help="Held-out test points (not used for fitting).")] = 8,
    color: Annotated[str, typer.Option("--color", help="Colour of the calibration cube.")] = "red",
    vision: Annotated[Path | None, typer.Option("--vision", help="HSV thresholds (default: calib/vision.yaml).")] = None,
    interactive: Annotated[bool, typer.Option("--interactive", help="Prompt a person to place the cube at each point (real rig).")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Calibration file to write (default: calib/calibration.yaml; calib/calibration-<robot>.yaml for another robot than the cell's).")] = None,
    rerun: Annotated[Path | None, typer.Option("--rerun", help="A Rerun recording of the session (.rrd; wsort view opens it; needs wsort[viz]).")] = None,
    camera: Annotated[str, typer.Option("--camera", help="wrist (the camera on the arm, default) or scene (the cell's fixed camera: the arm carries a marker to known points, solvePnP).")] = "wrist",
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Calibrate pixel -> table automatically: visit points, place the cube, detect it, fit, verify on held-out points."""
    from wsort.calibration import METHODS, PUBLISHED_MM, run_calibration, save_calibration
    from wsort.config import load_cell
    from wsort.errors import InputError

    if camera not in ("wrist", "scene"):
        raise InputError(f"--camera: {camera!r} is not one of: wrist, scene")
    if method not in METHODS:
        raise InputError(f"--method: {method!r} is not one of: {', '.join(METHODS)}")
    cell = load_cell(cell_file, robot)
    if camera == "scene":
        _calibrate_scene(cell, out, lighting, seed, noise, cell_file, vision, color)
        return
    if rerun is not None:
        from wsort.sim.recording import import_rerun

        import_rerun()  # fail before anything runs
    k = parse_distortion(distortion)
    from wsort.config import check_outputs
    from wsort.resources import calib_path

    if out is None:
        out = Path("calib") / cell.calibration_name
        out.parent.mkdir(exist_ok=True)
    check_outputs({"--out": out}, {"--vision": vision if vision is not None else calib_path("vision.yaml"),
                                   "--cell": cell_file})

    def prompt(message: str) -> None:
        typer.prompt(message, default="", show_default=False)

    with console.status("calibrating…") as status:
        run = run_calibration(cell, points=points, method=method, lighting=lighting, seed=seed, distortion=(k[0], k[1]),
                              noise=noise, vision_path=vision, color=color, undistort=undistort, holdout=holdout,
                              prompt=prompt if interactive else None, progress=lambda s: status.update(s),
                              rerun_path=rerun)
    path = save_calibration(run.calibration, out)

    t = Table(title=f"held-out points, {method} (fitted on {points} points)")
    for col in ("point", "x \\[m]", "y \\[m]", "pixel (u, v)", "error \\[mm]"):
        t.add_column(col, justify="right")
    for i, (obs, e) in enumerate(zip(run.heldout, run.errors_mm[method], strict=True)):
        t.add_row(str(i + 1), f"{obs.xy[0]:.3f}", f"{obs.xy[1]:.3f}", f"({obs.uv[0]:.2f}, {obs.uv[1]:.2f})", f"{e:.3f}")
    console.print(t)
    cond = f"distortion {k[0]:g},{k[1]:g}, {'undistorted' if undistort else 'not undistorted'}, noise {noise:g}, {lighting} light"
    s = Table(title=f"every method on the same points ({cond}) beside the published figures")
    for col in ("method", "mean \\[mm]", "max \\[mm]"):
        s.add_column(col, justify="right")
    for m, e in run.errors_mm.items():
        mark = " (saved)" if m == method else ""
        s.add_row(f"wsort {m}{mark}", f"{e.mean():.3f}", f"{e.max():.3f}")
    for name, (mean, mx) in PUBLISHED_MM.items():
        s.add_row(f"published: {name}", f"{mean:.1f}", f"{mx:.1f}")
    console.print(s)
    console.print(f"wrote [bold]{path}[/]" + (f", {rerun}" if rerun is not None else ""))


def _calibrate_scene(cell: Any, out: Path | None, lighting: str, seed: int, noise: float, cell_file: Path | None,
                     vision: Path | None, color: str) -> None:
    """``wsort calibrate --camera scene``: the arm carries the marker to known points; solvePnP; held-out errors."""
    from wsort.calibration import PUBLISHED_MM
    from wsort.calibration.scene import save_scene_calibration
    from wsort.calibration.scene_procedure import run_scene_calibration
    from wsort.config import check_outputs
    from wsort.errors import ConfigError

    if cell.scene_camera is None:
        raise ConfigError(cell.source, "scene_camera", "missing: the cell has no fixed scene camera to calibrate")
    if out is None:
        out = Path("calib") / cell.scene_calibration_name
        out.parent.mkdir(exist_ok=True)
    check_outputs({"--out": out}, {"--cell": cell_file})
    with console.status("calibrating the scene camera…") as status:
        run = run_scene_calibration(cell, lighting=lighting, seed=seed, noise=noise, vision_path=vision, color=color,
                                    progress=lambda s: status.update(s))
    cal = run.calibration
    path = save_scene_calibration(cal, out)
    err = cal.heldout_error_mm
    s = Table(title=f"scene camera, {len(cal.fit_points)} marker points fitted (solvePnP), {len(err)} held out "
                    f"at z = {cal.heldout_points[0][2] if len(err) else 0:.3f} m ({lighting} light, noise {noise:g})")
    for col in ("", "mean \\[mm]", "max \\[mm]"):
        s.add_column(col, justify="right")
    s.add_row("wsort scene camera, held-out marker points", f"{err.mean():.3f}", f"{err.max():.3f}")
    ce = cal.cube_error_mm
    if len(ce):
        s.add_row(f"wsort scene camera, {len(ce)} held-out cubes (detected)", f"{ce.mean():.3f}", f"{ce.max():.3f}")
    for name, (mean, mx) in PUBLISHED_MM.items():
        s.add_row(f"published: {name}", f"{mean:.1f}", f"{mx:.1f}")
    console.print(s)
    for line in run.skipped:
        console.print(f"[yellow]skipped:[/] {line[:160]}", highlight=False)
    console.print(f"wrote [bold]{path}[/]")
