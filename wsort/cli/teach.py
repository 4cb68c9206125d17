"""``wsort teach``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Lighting, Robot, Seed


@app.command()
def teach(
    scenario: Annotated[str, typer.Option("--scenario", "-s", help="A teaching scenario of data/scenarios.yaml (mode teach).")] = "teach",
    seed: Seed = 0,
    lighting: Lighting = "neutral",
    out: Annotated[Path, typer.Option("--out", "-o", help="The rules.yaml to write (wsort sort --rules reads it).")] = Path("calib/rules.yaml"),
    results: Annotated[Path, typer.Option("--results", help="The session's record: every learning state and event, the learned drops and their scores (YAML).")] = Path("teach.yaml"),
    video: Annotated[Path | None, typer.Option("--video", help="The scene camera's view of the demonstration, with the learner's state (.mp4 or .avi).")] = None,
    rerun: Annotated[Path | None, typer.Option("--rerun", help="A Rerun recording of the session (.rrd: the scene camera's frames, the learner's states and events, the learned boxes; needs wsort[viz]).")] = None,
    vision: Annotated[Path | None, typer.Option("--vision", help="HSV thresholds (default: calib/vision.yaml).")] = None,
    scene_calib: Annotated[Path | None, typer.Option("--scene-calib", help="The scene camera's calibration (default: calib/scene-calibration.yaml; -<robot> for another robot; wsort calibrate --camera scene writes it).")] = None,
    fps: Annotated[float, typer.Option("--fps", min=10.0, max=60.0, help="Scene-camera frames per second of simulated time while watching.")] = 10.0,
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Watch a demonstration through the fixed scene camera and learn where each (colour, shape) goes.

    A simulated hand takes one object of each colour from the recognition area and drops it over a container;
    the learner tracks the objects, sees each release come to rest, and writes the rule per (colour, shape):
    the drop position and the container's extent. Exit code 0 when every demonstrated colour was learned
    within 1 cm of where the hand really opened (scored from the simulator), 1 otherwise, 2 for bad input.
    """
    from wsort.config import check_outputs, get_scenario, load_cell, write_yaml
    from wsort.config.rules import save_rules
    from wsort.resources import calib_path
    from wsort.teach.session import run_teach

    cell = load_cell(cell_file, robot)
    get_scenario(cell, scenario)  # fail early
    out.parent.mkdir(parents=True, exist_ok=True)
    if rerun is not None:
        from wsort.sim.recording import import_rerun

        import_rerun()  # fail before anything runs
    check_outputs({"--out": out, "--results": results, "--video": video, "--rerun": rerun}, {
        "--vision": vision if vision is not None else calib_path("vision.yaml"),
        "--scene-calib": scene_calib if scene_calib is not None else calib_path(cell.scene_calibration_name),
        "--cell": cell_file})
    with console.status("watching the demonstration…") as status:
        res = run_teach(cell, scenario, seed=seed, lighting=lighting, vision_path=vision,
                        scene_calibration_path=scene_calib, video_path=video, fps=fps, rerun_path=rerun,
                        source=f"wsort teach --scenario {scenario} --seed {seed} --robot {cell.robot.name}",
                        on_event=lambda ev: status.update(f"{ev.t:6.2f} s  {ev.state}: {ev.message[:70]}"))
    path = save_rules(out, res.rules, header=f"wsort teach --scenario {scenario} --seed {seed} --robot "
                      f"{cell.robot.name}: the sorting rule learned from the demonstration")
    write_yaml(results, res.to_yaml(), header=f"wsort teach --scenario {scenario} --seed {seed} --robot "
               f"{cell.robot.name}: the learning cycle's events and the learned drops scored against ground truth")
    for ev in res.events:
        console.print(f"[dim]{ev.t:6.2f} s[/] [cyan]{ev.state}[/] {ev.message}", highlight=False)
    _summary(res)
    console.print(f"{res.frames} scene-camera frames at {res.fps:.1f} fps over {res.sim_time_s:.1f} s simulated "
                  f"(wall {res.wall_time_s:.1f} s); wrote [bold]{path}[/], {results}" + (f", {video}" if video else ""))
    raise typer.Exit(0 if res.success else 1)


def _summary(res: Any) -> None:
    t = Table(title="learned, scored against the demonstrator (ground truth)")
    for col in ("colour", "shape", "learned drop \\[m]", "true release \\[m]", "error \\[mm]", "box \\[m]", "in its container"):
        t.add_column(col, justify="right")
    for d in res.drops:
        learned = "-" if d.learned_xy is None else f"({d.learned_xy[0]:.4f}, {d.learned_xy[1]:.4f})"
        box = "-" if d.box is None else (f"x {d.box.x[0]:.3f}..{d.box.x[1]:.3f}, y {d.box.y[0]:.3f}..{d.box.y[1]:.3f}")
        err = "-" if math.isnan(d.error_mm) else f"{d.error_mm:.2f}"
        t.add_row(d.color, d.shape, learned, f"({d.true_xy[0]:.4f}, {d.true_xy[1]:.4f})", err, box,
                  "yes" if d.in_container else "[red]no[/]")
    console.print(t)
