"""``wsort export`` and ``wsort replay``: a run's motion as ROS 2 messages, and such a file back in physics."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Robot

Vmax = Annotated[str | None, typer.Option("--vmax", help="Joint velocity limit [rad/s] to check against: one value or one per joint (default: the robot's).")]
Amax = Annotated[str | None, typer.Option("--amax", help="Joint acceleration limit [rad/s^2] to check against (default: the robot's).")]


@app.command()
def export(
    source: Annotated[Path, typer.Argument(help="A results folder (results.yaml + joints.csv), a joints.csv, or a wsort trajectory YAML / bag to re-export.")],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Trajectory YAML (ros2 topic pub layout); default run.yaml unless only --bag is given.")] = None,
    bag: Annotated[Path | None, typer.Option("--bag", help="Also write a ROS 2 bag folder (sqlite3) for ros2 bag play.")] = None,
    rate: Annotated[float | None, typer.Option("--rate", help="Resample the trajectories at this rate [Hz] (default: as executed, the simulation rate).")] = None,
    speed: Annotated[float, typer.Option("--speed", help="Fraction (0, 1] of the planned speed: every time divided by it (a first run on hardware).")] = 1.0,
    scenario: Annotated[str | None, typer.Option("--scenario", "-s", help="Scenario of the run (default: from results.yaml).")] = None,
    seed: Annotated[int | None, typer.Option("--seed", help="Seed of the run (default: from results.yaml).")] = None,
    cubes: Annotated[int | None, typer.Option("--cubes", min=1, help="Cube count of a random scenario (default: from results.yaml).")] = None,
    lighting: Annotated[str | None, typer.Option("--lighting", "-l", help="Lighting of the run (default: from results.yaml).")] = None,
    vmax: Vmax = None,
    amax: Amax = None,
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Write the executed motion of a run as ROS 2 messages: a JointTrajectory per move, the tool commands between.

    The trajectories are checked against the robot's limits at their sampling rate first; one over them is
    refused (exit 2) and nothing is written.
    """
    from wsort.cli.sort import parse_limit
    from wsort.config import load_cell
    from wsort.ros import export_program, load_program, program_from_results, read_messages

    meta: dict[str, Any] = {}
    if source.is_file() and source.name == "results.yaml":  # a results file stands for its folder
        source = source.parent
    is_program = source.is_dir() and (source / "metadata.yaml").is_file() or (source.is_file() and source.suffix in (".yaml", ".yml"))
    msgs = read_messages(source) if is_program else None
    if msgs is not None:
        meta = msgs[1]
    cell = load_cell(cell_file, robot or meta.get("robot")).with_limits(parse_limit(vmax, "--vmax"), parse_limit(amax, "--amax"))
    if msgs is not None:
        program = load_program(source, cell, msgs)
        over = {k: v for k, v in (("scenario", scenario), ("seed", seed), ("cubes", cubes), ("lighting", lighting)) if v is not None}
        if over:
            from wsort.ros import RobotProgram
            program = RobotProgram(program.commands, {**dict(program.metadata), **over})
    else:
        program = program_from_results(source, cell, overrides={"scenario": scenario, "seed": seed, "cubes": cubes,
                                                                 "lighting": lighting})
    if out is None and bag is None:
        out = Path("run.yaml")
    summary = export_program(program, cell, yaml_path=out, bag_path=bag, rate_hz=rate, speed=speed, source=source,
                             header=f"wsort export {source}: ROS 2 messages of the executed motion")
    _print_export(summary)


def _print_export(summary: Any) -> None:
    topics = ", ".join(f"{t} x{n}" for t, n in summary.topics.items())
    console.print(f"{summary.trajectories} trajectories at {summary.rate_hz:g} Hz, {summary.tool_commands} tool commands "
                  f"({topics}); limits used: velocity {summary.limits.velocity_ratio:.4f}, acceleration "
                  f"{summary.limits.acceleration_ratio:.4f}")
    console.print("wrote " + ", ".join(f"[bold]{p}[/]" for p in summary.paths))


@app.command()
def replay(
    file: Annotated[Path, typer.Argument(help="A wsort trajectory YAML file or a ROS 2 bag folder.")],
    scenario: Annotated[str | None, typer.Option("--scenario", "-s", help="Scenario to replay in (default: the file's).")] = None,
    seed: Annotated[int | None, typer.Option("--seed", help="Seed (default: the file's, else 0).")] = None,
    cubes: Annotated[int | None, typer.Option("--cubes", min=1, help="Cube count of a random scenario (default: the file's).")] = None,
    lighting: Annotated[str | None, typer.Option("--lighting", "-l", help="Lighting (default: the file's, else neutral).")] = None,
    vmax: Vmax = None,
    amax: Amax = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write the replay's results YAML there.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the results as JSON instead of tables.")] = False,
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Execute a trajectory file open loop in the simulated cell, score it and compare it with the run that made it.

    Refused (exit 2): joint names the robot does not have, a trajectory over its limits. Exit code 0 when every
    cube ended on its pad, 1 when any did not.
    """
    from wsort.cli.sort import parse_limit
    from wsort.config import load_cell, write_yaml
    from wsort.errors import InputError
    from wsort.ros import load_program, read_messages
    from wsort.ros import replay as run_replay

    msgs = read_messages(file)
    meta = msgs[1]
    cell = load_cell(cell_file, robot or meta.get("robot")).with_limits(parse_limit(vmax, "--vmax"), parse_limit(amax, "--amax"))
    program = load_program(file, cell, msgs)
    scn = scenario or meta.get("scenario")
    if not scn:
        raise InputError(f"{file}: no scenario in the file's metadata; give --scenario")
    n_cubes = cubes if cubes is not None else meta.get("cubes")
    res = run_replay(program, cell, scenario=str(scn), seed=int(seed if seed is not None else meta.get("seed") or 0),
                     cubes=n_cubes, lighting=str(lighting or meta.get("lighting") or "neutral"), source=file)
    doc = res.to_yaml()
    if out is not None:
        write_yaml(out, doc, header=f"wsort replay {file}: physics-scored")
    if as_json:
        console.print_json(json.dumps(doc))
    else:
        _print_replay(res, file)
    raise typer.Exit(0 if res.success else 1)


def _print_replay(res: Any, file: Path) -> None:
    t = Table(title=f"replay of {file} in {res.scenario} (seed {res.seed}, {res.lighting} light): "
                    f"{'[green]all sorted[/]' if res.success else '[red]NOT all sorted[/]'}")
    for col in ("colour", "final (x, y) \\[m]", "recorded (x, y) \\[m]", "moved \\[mm]", "pad", "sorted"):
        t.add_column(col, justify="right")
    for c, s in zip(res.comparison, res.cubes, strict=True):
        rec = "-" if c.recorded is None else f"({c.recorded[0]:.4f}, {c.recorded[1]:.4f})"
        d = "-" if c.displacement_mm is None else f"{c.displacement_mm:.3f}"
        t.add_row(c.color, f"({c.final[0]:.4f}, {c.final[1]:.4f})", rec, d, s.pad or "-",
                  "yes" if s.sorted else "[red]no[/]")
    console.print(t)
    line = f"task time [bold]{res.task_time_s:.4f} s[/]"
    if res.recorded_task_time_s is not None:
        diff = res.task_time_s - res.recorded_task_time_s
        line += f" (recorded {res.recorded_task_time_s:.4f} s, {diff:+.4f} s = {diff / res.step_s:+.1f} steps)"
    line += f"; lower bound {res.lower_bound_s:.4f} s"
    if res.recorded_lower_bound_s is not None:
        line += f" (recorded {res.recorded_lower_bound_s:.4f} s)"
    line += f", ratio {res.ratio:.3f}; {res.trajectories} trajectories, {res.tool_commands} tool commands"
    console.print(line)
    if res.late_s > res.step_s:
        console.print(f"[yellow]a command started {res.late_s:.3f} s after its time (the previous one still ran)[/]")
    for c in res.collisions:
        console.print(f"[yellow]contact:[/] {c}")
