"""``wsort sort``."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.live import Live
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Cubes, Lighting, Robot, Seed, check_cubes

COURSE_TASKS = ("ABC", "E", "BCD", "random")  # --scenario all, in the course's order
def parse_limit(text: str | None, option: str) -> float | list[float] | None:
    from wsort.config import parse_float_list

    if text is None:
        return None
    vals = parse_float_list(text, option)
    return vals[0] if len(vals) == 1 else vals


@app.command()
def sort(
    scenario: Annotated[str, typer.Option("--scenario", "-s", help="ABC, BCD, E, random, or all (the course's tasks in order).")] = "ABC",
    seed: Seed = 0,
    cubes: Cubes = None,
    lighting: Lighting = "neutral",
    vmax: Annotated[str | None, typer.Option("--vmax", help="Joint velocity limit [rad/s]: one value or one per joint.")] = None,
    amax: Annotated[str | None, typer.Option("--amax", help="Joint acceleration limit [rad/s^2]: one value or one per joint.")] = None,
    planner: Annotated[str, typer.Option("--planner", help="wsort, or a baseline: stop-and-go, moveit-defaults.")] = "wsort",
    vision: Annotated[Path | None, typer.Option("--vision", help="HSV thresholds (default: calib/vision.yaml).")] = None,
    calib: Annotated[Path | None, typer.Option("--calib", help="Pixel -> table calibration (default: calib/calibration.yaml).")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Results YAML.")] = Path("results.yaml"),
    log: Annotated[Path | None, typer.Option("--log", help="Joint log CSV: one row per simulation step.")] = None,
    video: Annotated[Path | None, typer.Option("--video", help="A demo video of the run (.mp4 or .avi, 30 fps).")] = None,
    rerun: Annotated[Path | None, typer.Option("--rerun", help="A Rerun recording of the run (.rrd; wsort view opens it; needs wsort[viz]).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the results as JSON instead of tables.")] = False,
    trajectory_out: Annotated[Path | None, typer.Option("--trajectory-out", help="Write the executed motion as ROS 2 messages (YAML, ros2 topic pub layout).")] = None,
    bag: Annotated[Path | None, typer.Option("--bag", help="Write the executed motion as a ROS 2 bag folder.")] = None,
    fault: Annotated[str | None, typer.Option("--fault", help="Inject faults NAME[,NAME]: slip, bump, light, noise, occlude, missing, hang, jam (see README).")] = None,
    command_timeout: Annotated[float, typer.Option("--command-timeout", min=0.1, max=86400.0, help="Real time [s] a cell command may take (plus 10x its own duration) before the cell is taken for hung.")] = 120.0,
    rules: Annotated[Path | None, typer.Option("--rules", help="Sort by this rules.yaml ((colour, shape) -> box; wsort teach writes one) instead of the cell's pads.")] = None,
    on_unknown: Annotated[str, typer.Option("--on-unknown", help="An object no rule covers: skip (reported) or stop the run.")] = "skip",
    max_pushes: Annotated[int, typer.Option("--max-pushes", min=0, max=100, help="Singulation pushes per run at most: when every cube left is blocked (touching, or too close for the fingers), push one apart (0: never push; blocked cubes are skipped).")] = 6,  # wsort.sort.controller.DEFAULT_MAX_PUSHES
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """See, pick and place every cube on the pad of its colour (or, with --rules, in its rule's box) until the
    recognition area is empty.

    Exit code 0 when every cube ended on its pad or in its box (measured in physics), 1 when any did not, 2 for
    bad input.
    """
    from wsort.config import atomic_write_text, dump_yaml, get_scenario, load_cell
    from wsort.robots.limits import check_limits
    from wsort.sim.episode import run_sort

    cell = load_cell(cell_file, robot).with_limits(parse_limit(vmax, "--vmax"), parse_limit(amax, "--amax"))
    if vmax is not None or amax is not None:
        check_limits(cell.robot, cell.limits.velocity, cell.limits.acceleration)
    from wsort.sim.faults import parse_faults

    faults = parse_faults(fault)
    from wsort.cli.app import fail
    from wsort.sort.placing import ON_UNKNOWN

    if on_unknown not in ON_UNKNOWN:
        raise fail(f"--on-unknown: {on_unknown!r} is not one of: {', '.join(ON_UNKNOWN)}")
    taught = None
    if rules is not None:
        from wsort.config.rules import load_rules

        taught = load_rules(rules, colors=tuple(cell.colors))
    names = list(COURSE_TASKS) if scenario == "all" else [scenario]
    for n in names:
        get_scenario(cell, n)  # fail early, before anything runs
    check_cubes(cell, scenario, cubes)
    from wsort.motion.baselines import planner_options

    if rerun is not None:
        from wsort.sim.recording import import_rerun

        import_rerun()  # fail before anything runs
    opts = planner_options(planner)

    def per_run(path: Path | None, n: str) -> Path | None:
        suffix = f"-{n}" if len(names) > 1 else ""
        return path.with_name(f"{path.stem}{suffix}{path.suffix}") if path else None

    _check_paths(cell, names, out, log, video, vision, calib, cell_file, per_run, rules)
    results = []
    written: list[Path] = []
    for n in names:
        log_path, video_path = per_run(log, n), per_run(video, n)
        suffix = f"-{n}" if len(names) > 1 else ""
        ros_paths = (trajectory_out.with_name(f"{trajectory_out.stem}{suffix}{trajectory_out.suffix}") if trajectory_out else None,
                     bag.with_name(f"{bag.name}{suffix}") if bag else None)
        recorders: list[Any] = []
        rerun_path = rerun.with_name(f"{rerun.stem}{suffix}{rerun.suffix}") if rerun else None
        status = _Status(n)
        live = contextlib.nullcontext() if as_json else Live(status.render(), console=console, transient=True)
        with live:
            def on_event(ev: Any, live: Any = live, status: _Status = status) -> None:
                status.update(ev)
                if isinstance(live, Live):
                    live.update(status.render())

            res = run_sort(cell, n, seed=seed, cubes=cubes, lighting=lighting, vision_path=vision, calibration_path=calib,
                           planner=opts, log_path=log_path, video_path=video_path, on_event=on_event,
                           wrap_cell=_recording(recorders) if any(ros_paths) else None, rerun_path=rerun_path,
                           faults=faults, command_timeout_s=command_timeout, rules=taught, rules_path=rules,
                           on_unknown=on_unknown, max_pushes=max_pushes)
        results.append(res)
        if recorders:
            from wsort.ros import export_program, run_metadata

            meta = run_metadata(cell, res, planner=planner, cubes=cubes, source="wsort sort")
            export_program(recorders[0].program(meta), cell, yaml_path=ros_paths[0], bag_path=ros_paths[1],
                           source=f"wsort sort --scenario {n}", header=f"wsort sort --scenario {n} --seed {seed}: "
                           "ROS 2 messages of the executed motion")
        written += [p for p in (log_path, video_path, rerun_path, *ros_paths) if p is not None]
        if not as_json:
            _summary(res, planner)
    doc: dict[str, Any] = results[0].to_yaml() if len(results) == 1 else {
        "version": 1, "scenario": "all", "success": all(r.success for r in results), "runs": [r.to_yaml() for r in results]}
    atomic_write_text(out, "# wsort sort: results (physics-scored)\n" + dump_yaml(doc))
    if as_json:
        console.print_json(json.dumps(doc))
    else:
        extra = [str(p) for p in written]
        console.print(f"wrote [bold]{out}[/]" + "".join(f", {p}" for p in extra))
    raise typer.Exit(0 if all(r.success for r in results) else 1)


def _recording(into: list[Any]) -> Any:
    """A ``run_sort`` cell wrapper that records every command (kept in ``into``)."""
    from wsort.ros import RecordingCell

    def wrap(sim: Any) -> Any:
        into.append(RecordingCell(sim))
        return into[-1]

    return wrap


def _check_paths(cell: Any, names: list[str], out: Path, log: Path | None, video: Path | None, vision: Path | None,
                 calib: Path | None, cell_file: Path | None, per_run: Any, rules: Path | None = None) -> None:
    """Every output writable, distinct and none an input, before any physics runs."""
    from wsort.config import check_outputs
    from wsort.resources import calib_path

    outputs: dict[str, Path | None] = {"--out": out}
    for n in names:
        tag = f" ({n})" if len(names) > 1 else ""
        outputs[f"--log{tag}"] = per_run(log, n)
        outputs[f"--video{tag}"] = per_run(video, n)
    inputs = {"--vision": vision if vision is not None else calib_path("vision.yaml"),
              "--calib": calib if calib is not None else calib_path(cell.calibration_name), "--cell": cell_file,
              "--rules": rules}
    check_outputs(outputs, inputs)


class _Status:
    def __init__(self, scenario: str) -> None:
        self.scenario = scenario
        self.state = "start"
        self.message = ""
        self.t = 0.0
        self.placed = 0

    def update(self, ev: Any) -> None:
        self.state, self.message, self.t = ev.state, ev.message, ev.t
        if ev.state == "verify_place" and ev.message.startswith("released"):
            self.placed += 1

    def render(self) -> Table:
        t = Table.grid(padding=(0, 2))
        t.add_row(f"[bold]{self.scenario}[/]", f"t = {self.t:6.2f} s", f"[cyan]{self.state}[/]",
                  f"{self.placed} placed", self.message[:70])
        return t


def _summary(res: Any, planner: str) -> None:
    t = Table(title=f"{res.scenario} (seed {res.seed}, {res.lighting} light, {planner}): "
                    f"{'[green]all sorted[/]' if res.success else '[red]NOT all sorted[/]'}")
    for col in ("colour", "start (x, y) \\[m]", "final (x, y) \\[m]", "pad" if res.rules is None else "box", "sorted", "fate"):
        t.add_column(col, justify="right")
    unknown = {u.split(" ")[0] for u in res.unknown}
    stories = [f.summary for f in res.fates]
    for i, c in enumerate(res.cubes):
        verdict = "yes" if c.sorted else "[yellow]unknown[/]" if c.color in unknown else "[red]no[/]"
        t.add_row(c.color, f"({c.start[0]:.3f}, {c.start[1]:.3f})", f"({c.final[0]:.3f}, {c.final[1]:.3f})",
                  c.pad or "-", verdict, stories[i][:40] if i < len(stories) else "")
    console.print(t)
    console.print(f"task time [bold]{res.task_time_s:.2f} s[/], [bold]{res.ratio_best:.3f}[/] x the best bound "
                  f"{res.lower_bound_best_s:.2f} s ({res.ratio:.3f} x {res.lower_bound_s:.2f} s, the bound of its own "
                  f"stops), {res.picks} picks, {res.retries} retries, wall time {res.wall_time_s:.2f} s")
    if res.lower_bound_best_s < res.lower_bound_search_s:
        console.print(f"the best bound is this run's own stops: the search's {res.lower_bound_search_s:.2f} s was "
                      "higher (it samples a redundant arm's self-motion at its IK branches)")
    for s in res.skipped:
        console.print(f"[yellow]skipped:[/] {s}")
    for u in res.unknown:
        console.print(f"[yellow]unknown ({res.on_unknown}):[/] {u}", highlight=False)
    for p in res.pushes:
        seen = "not seen after it" if p["to_measured"] is None else f"seen at ({p['to_measured'][0]:.3f}, {p['to_measured'][1]:.3f})"
        console.print(f"[cyan]pushed[/] the {p['color']} cube at ({p['from'][0]:.3f}, {p['from'][1]:.3f}) "
                      f"{p['distance_mm']:.0f} mm at {p['direction_deg']:.0f} deg to ({p['to_planned'][0]:.3f}, "
                      f"{p['to_planned'][1]:.3f}), {seen}", highlight=False)
    if res.release_retries:
        console.print(f"[yellow]the tool did not let go[/] at {res.release_retries} release"
                      f"{'s' if res.release_retries > 1 else ''}: closed and opened again")
    for r in res.faults:
        console.print(f"[magenta]fault {r.name}[/] at t={r.t:.2f} s: {r.detail}", highlight=False)
    if res.stopped:
        console.print(f"[red]stopped:[/] {res.stopped}", highlight=False)
