"""``wsort bench``: the competition as a command -- every planner on the same trials, scored in physics."""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Cubes, Robot

if TYPE_CHECKING:
    from collections.abc import Sequence

    from wsort.bench import Aggregate, Trial, TrialFn, TrialResult, TrialSettings

DEFAULT_SCENARIOS = "ABC,BCD,E,random"


@app.command()
def bench(
    scenarios: Annotated[str, typer.Option("--scenarios", help="Comma list of scenarios.")] = DEFAULT_SCENARIOS,
    seeds: Annotated[str, typer.Option("--seeds", help="Seeds: ranges and comma lists, e.g. 0-49 or 0-4,7.")] = "0-9",
    lighting: Annotated[str, typer.Option("--lighting", help="Comma list of lighting presets (neutral, warm, cold, dim).")] = "neutral",
    planners: Annotated[str, typer.Option("--planners", help="Comma list of: wsort, stop-and-go, moveit-defaults.")] = "wsort,stop-and-go,moveit-defaults",
    moveit_seeds: Annotated[str | None, typer.Option("--moveit-seeds", help="Seeds of the MoveIt-defaults baseline (10x the physics of a run): a subset of --seeds, or 'all' (default: the first seed).")] = None,
    cubes: Cubes = None,
    jobs: Annotated[int | None, typer.Option("--jobs", "-j", min=1, help="Worker processes (default: the number of cores); results do not depend on it.")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Every trial and the aggregates (YAML).")] = Path("bench.yaml"),
    report: Annotated[Path | None, typer.Option("--report", help="Markdown report with the tables.")] = Path("bench.md"),
    plots: Annotated[Path | None, typer.Option("--plots", help="Folder for the PNG plots (created if missing).")] = None,
    vision: Annotated[Path | None, typer.Option("--vision", help="HSV thresholds (default: calib/vision.yaml).")] = None,
    calib: Annotated[Path | None, typer.Option("--calib", help="Pixel -> table calibration (default: calib/calibration.yaml).")] = None,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="Synthetic trials without physics, to check the outputs.")] = False,
    cell_file: CellFile = None,
    robot: Robot = None,
) -> None:
    """Run the competition: each planner on the same trials, task time against the lower bound, side by side.

    Exit code 0 when no trial failed, 1 when any did (crashed or left a cube unsorted), 2 for bad input.
    """
    import datetime
    import tempfile

    from wsort.bench import (
        JointLogRequest,
        TrialSettings,
        aggregate,
        bench_document,
        default_jobs,
        make_spec,
        markdown_report,
        run_trial,
        synthetic_trial,
    )
    from wsort.bench.plots import write_plots
    from wsort.config import atomic_write_text, lighting_names, load_cell, load_scenarios, write_yaml
    from wsort.errors import InputError

    cell = load_cell(cell_file, robot)
    scns = load_scenarios(cell)
    spec = make_spec(scenarios=scenarios, seeds=seeds, lighting=lighting, planners=planners, moveit_seeds=moveit_seeds,
                     cubes=cubes, known_scenarios=list(scns), known_lighting=lighting_names(),
                     fixed_scenarios=[n for n, sc in scns.items() if sc.mode != "random"])
    if plots is not None:
        if plots.exists() and not plots.is_dir():
            raise InputError(f"--plots: {plots} is not a folder")
        plots.mkdir(parents=True, exist_ok=True)
    for option, path in (("--out", out), ("--report", report)):
        if path is not None and not path.parent.is_dir():
            raise InputError(f"{option}: folder {path.parent} does not exist")
    n_jobs = jobs if jobs is not None else default_jobs()
    trials = spec.trials()

    with tempfile.TemporaryDirectory(prefix="wsort-bench-") as tmp:
        log_req = None
        if plots is not None:
            log_trial = next((t for t in trials if t.planner == "wsort"), trials[0])
            log_req = JointLogRequest(log_trial, Path(tmp) / "joint_log.csv")
        settings = TrialSettings(cell_path=cell_file, vision_path=vision, calibration_path=calib, cubes=cubes,
                                 joint_log=log_req, robot=robot)
        t0 = time.perf_counter()
        results = _run_with_progress(trials, settings, n_jobs, synthetic_trial if dry_run else run_trial)
        wall_time_s = time.perf_counter() - t0
        aggregates = aggregate(results)
        pngs: list[Path] = []
        if plots is not None:
            pngs = write_plots(results, plots, joint_log=log_req.path if log_req else None,
                               joint_log_trial=log_req.trial if log_req else None,
                               velocity_limits=cell.limits.velocity)

    wall = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"), "jobs": n_jobs,
            "wall_time_s": round(wall_time_s, 2),
            "outputs": {"out": str(out), "report": str(report) if report else None,
                        "plots": [str(p) for p in pngs]}}
    doc = bench_document(spec, results, aggregates, wall, dry_run=dry_run)
    write_yaml(out, doc, header="wsort bench: every trial and the aggregates (physics-scored)\n"
                                "keys named 'wall' hold what varies between identical runs (wall clock, jobs, date)")
    if report is not None:
        folder = report.parent.resolve()
        atomic_write_text(report, markdown_report(spec, results, aggregates, wall_time_s=wall_time_s, jobs=n_jobs,
                                                  plots=[p.resolve() for p in pngs], relative_to=folder,
                                                  dry_run=dry_run))
    _summary(aggregates, results)
    console.print(f"wrote [bold]{out}[/]" + (f", {report}" if report else "")
                  + (f", {len(pngs)} plots in {plots}" if plots is not None else "")
                  + f" ({wall_time_s:.0f} s wall, {n_jobs} jobs)")
    raise typer.Exit(1 if any(r.failed for r in results) else 0)


def _run_with_progress(trials: Sequence[Trial], settings: TrialSettings, jobs: int,
                       trial_fn: TrialFn) -> tuple[TrialResult, ...]:
    """Run the trials under a progress bar; print each failure as it arrives."""
    from wsort.bench import run_trials

    failed = 0
    columns = (TextColumn("[bold]bench[/]"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[failed]}"),
               TimeElapsedColumn(), TimeRemainingColumn(), TextColumn("{task.description}"))
    with Progress(*columns, console=console, transient=True) as progress:
        task = progress.add_task("", total=len(trials), failed="")

        def on_result(res: TrialResult) -> None:
            nonlocal failed
            if res.failed:
                failed += 1
                why = res.error or f"{res.sorted_count}/{res.cube_count} sorted"
                progress.console.print(f"[red]failed:[/] {res.trial.label}: {why}", highlight=False)
            progress.update(task, advance=1, description=res.trial.label,
                            failed=f"[red]{failed} failed[/]" if failed else "")

        return run_trials(trials, trial_fn=trial_fn, settings=settings, jobs=jobs, on_result=on_result)


def _summary(aggregates: tuple[Aggregate, ...], results: tuple[TrialResult, ...]) -> None:
    import math

    from wsort.bench.report import PLANNER_TITLES, headline
    from wsort.bench.spec import PLANNERS

    planners = [p for p in PLANNERS if any(a.planner == p for a in aggregates)]
    failed = sum(r.failed for r in results)
    t = Table(title=f"wsort bench: {len(results)} trials, "
                    + (f"[red]{failed} failed[/]" if failed else "[green]0 failed[/]"))
    t.add_column("scenario")
    for p in planners:
        t.add_column(f"{PLANNER_TITLES[p]} [s]", justify="right")
    t.add_column("bound [s]", justify="right")
    for p in planners:
        t.add_column(f"{PLANNER_TITLES[p]} / bound", justify="right")
    t.add_column("failed", justify="right")

    def num(v: float, d: int) -> str:
        return f"{v:.{d}f}" if math.isfinite(v) else "-"

    for h in headline(aggregates):
        t.add_row(h.scenario, *[num(h.time_s.get(p, math.nan), 2) for p in planners], num(h.lower_bound_s, 2),
                  *[num(h.ratio.get(p, math.nan), 3) for p in planners], f"{h.failures}/{h.count}")
    console.print(t)
