"""``wsort bench``: the competition as a command -- every planner on the same trials, scored in physics."""

from __future__ import annotations

import bisect
import math
import statistics
import time
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

from wsort.cli.app import app, console
from wsort.cli.options import CellFile, Cubes, Robot

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence

    from wsort.bench import Aggregate, Journal, Trial, TrialExecutor, TrialFn, TrialResult, TrialSettings
    from wsort.bench.memory import MemoryTrace

DEFAULT_SCENARIOS = "ABC,BCD,E,random"


@app.command()
def bench(
    scenarios: Annotated[str, typer.Option("--scenarios", help="Comma list of scenarios.")] = DEFAULT_SCENARIOS,
    seeds: Annotated[str, typer.Option("--seeds", help="Seeds: ranges and comma lists, e.g. 0-49 or 0-4,7.")] = "0-9",
    lighting: Annotated[str, typer.Option("--lighting", help="Comma list of lighting presets (neutral, warm, cold, dim).")] = "neutral",
    planners: Annotated[str, typer.Option("--planners", help="Comma list of: wsort, stop-and-go, moveit-defaults.")] = "wsort,stop-and-go,moveit-defaults",
    moveit_seeds: Annotated[str | None, typer.Option("--moveit-seeds", help="Seeds of the MoveIt-defaults baseline (10x the physics of a run): a subset of --seeds, or 'all' (default: the first seed).")] = None,
    cubes: Cubes = None,
    jobs: Annotated[int | None, typer.Option("--jobs", "-j", min=1, help="Worker processes of the local pool or of --cluster local (default: the number of cores); results do not depend on it.")] = None,
    cluster: Annotated[str | None, typer.Option("--cluster", help="Run the trials on a Dask cluster: its scheduler's address (tcp://host:8786), or 'local' for a LocalCluster on 127.0.0.1 (needs wsort[cluster]).")] = None,
    scheduler_file: Annotated[Path | None, typer.Option("--scheduler-file", help="Run the trials on the Dask cluster of this scheduler file (dask scheduler --scheduler-file).")] = None,
    trial_timeout: Annotated[float | None, typer.Option("--trial-timeout", min=0.001, help="Wall-clock limit of one trial [s]; a trial past it is recorded as timed out (default: 20x its expected time, at least 60 s).")] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Continue an interrupted bench from its journal (none there: start it).")] = False,
    journal: Annotated[Path | None, typer.Option("--journal", help="Where finished trials are appended as they end (default: the --out file's name + .journal).")] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="Every trial and the aggregates (YAML).")] = Path("bench.yaml"),
    report: Annotated[Path | None, typer.Option("--report", help="Markdown report with the tables.")] = Path("bench.md"),
    plots: Annotated[Path | None, typer.Option("--plots", help="Folder for the PNG plots (created if missing).")] = None,
    vision: Annotated[Path | None, typer.Option("--vision", help="HSV thresholds (default: calib/vision.yaml).")] = None,
    calib: Annotated[Path | None, typer.Option("--calib", help="Pixel -> table calibration (default: calib/calibration.yaml).")] = None,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="Synthetic trials without physics, to check the outputs.")] = False,
    cell_file: CellFile = None,
    robot: Robot = None,
    rerun: Annotated[Path | None, typer.Option("--rerun", help="A Rerun recording of every trial into this folder (created; needs wsort[viz]).")] = None,
    rerun_failed: Annotated[bool, typer.Option("--rerun-failed", help="With --rerun: keep only the failed trials' recordings.")] = False,
    robots: Annotated[str | None, typer.Option("--robots", help="Comma list of robots to compare side by side, each on every trial (default: --robot, or the cell's).")] = None,
    command_timeout: Annotated[float | None, typer.Option("--command-timeout", min=0.1, max=86400.0, help="Real time [s] a cell command may take (plus 10x its own duration) before the trial's cell is taken for hung (default: a quarter of the least trial timeout, at most 120 s).")] = None,
    fault: Annotated[str | None, typer.Option("--fault", help="Inject faults into every trial's simulated cell: NAME[,NAME] of slip, bump, light, noise, occlude, missing, hang, jam; or 'random' for one per trial (drawn from the trial).")] = None,
) -> None:
    """Run the competition: each planner on the same trials, task time against the lower bound, side by side.

    Exit code 0 when no trial failed, 1 when any did (crashed, timed out or left a cube unsorted), 2 for bad
    input, 130 / 143 when interrupted by SIGINT / SIGTERM (the finished trials stay in the journal: --resume).
    """
    import dataclasses
    import datetime
    import tempfile

    from wsort.bench import (
        BenchInterrupted,
        Journal,
        TrialSettings,
        aggregate,
        bench_document,
        default_jobs,
        default_timeout_s,
        expected_trial_s,
        interrupts_raise,
        make_spec,
        markdown_report,
        run_trial,
        synthetic_trial,
    )
    from wsort.bench.plots import write_plots
    from wsort.bench.report import bench_options
    from wsort.calibration import load_calibration
    from wsort.config import atomic_write_text, lighting_names, load_cell, load_scenarios, write_yaml
    from wsort.errors import InputError
    from wsort.robots import load_robot
    from wsort.vision import load_vision

    if robot is not None and robots is not None:
        raise InputError("--robot and --robots: give one of the two")
    cell = load_cell(cell_file)
    names = [t.strip() for t in (robots or robot or cell.robot.name).split(",") if t.strip()]
    if not names:
        raise InputError(f"--robots: expected a comma list of robots, got {robots!r}")
    from wsort.robots import robot_names

    installed = set(robot_names())  # a robot given as a folder stays a folder (its name may be an installed one's)
    names = [load_robot(n).name if n in installed else str(load_robot(n).folder) for n in dict.fromkeys(names)]
    cell = cell.with_robot(names[0])
    scns = load_scenarios(cell)
    spec = make_spec(scenarios=scenarios, seeds=seeds, lighting=lighting, planners=planners, moveit_seeds=moveit_seeds,
                     cubes=cubes, known_scenarios=[n for n, sc in scns.items() if sc.mode != "teach"],  # teach: python -m wsort.teach.bench
                     known_lighting=lighting_names(),
                     fixed_scenarios=[n for n, sc in scns.items() if sc.mode != "random"], robots=names, faults=fault)
    if cluster is not None and scheduler_file is not None:
        raise InputError("--cluster and --scheduler-file: give one of the two")
    if scheduler_file is not None and not scheduler_file.is_file():
        raise InputError(f"--scheduler-file: {scheduler_file} is not a file")
    remote = scheduler_file is not None or (cluster is not None and cluster != "local")
    if remote and jobs is not None:
        raise InputError("--jobs: sets the workers of this machine; a Dask cluster's are its own (dask worker --nworkers N)")
    if plots is not None:
        if plots.exists() and not plots.is_dir():
            raise InputError(f"--plots: {plots} is not a folder")
        plots.mkdir(parents=True, exist_ok=True)
    journal_path = journal if journal is not None else out.with_name(out.name + ".journal")
    for option, path in (("--out", out), ("--report", report), ("--journal", journal_path)):
        if path is not None and not path.parent.is_dir():
            raise InputError(f"{option}: folder {path.parent} does not exist")
    if journal_path.resolve() in {out.resolve(), report.resolve() if report else None}:
        raise InputError(f"--journal: {journal_path} is also an output (--out or --report)")
    n_jobs = jobs if jobs is not None else default_jobs()
    trials = spec.trials()
    log_trial = next((t for t in trials if t.planner == "wsort"), trials[0]) if plots is not None else None
    from wsort.resources import calib_path

    settings = TrialSettings.from_files(cell_path=cell_file, vision_path=vision, cubes=cubes, log_trial=log_trial,
                                        calibration_path=calib if calib is not None else calib_path(cell.calibration_name))
    if calib is not None or len(names) == 1:  # one calibration file serves every trial (else: each robot's own)
        settings = dataclasses.replace(settings, calibration_for_any_robot=len(names) == 1 or calib is not None)
    if rerun_failed and rerun is None:
        raise InputError("--rerun-failed: needs --rerun DIR")
    if fault is not None and dry_run:
        raise InputError("--fault: a dry run has no physics to inject faults into")
    if rerun is not None:
        if dry_run:
            raise InputError("--rerun: a dry run has no physics to record")
        if rerun.exists() and not rerun.is_dir():
            raise InputError(f"--rerun: {rerun} is not a folder")
        from wsort.sim.recording import import_rerun

        import_rerun()  # fail before anything runs
        rerun.mkdir(parents=True, exist_ok=True)
        settings = dataclasses.replace(settings, rerun_dir=rerun.resolve(), rerun_failed=rerun_failed)
    load_vision(settings.vision.name if settings.vision else "")  # bad input: one line now, not in every trial
    load_calibration(settings.calibration.name if settings.calibration else "")

    def timeout_of(trial: Trial) -> float:
        return trial_timeout if trial_timeout is not None else default_timeout_s(trial, cubes=cubes, dry_run=dry_run)

    from wsort.cell.watchdog import DEFAULT_COMMAND_TIMEOUT_S

    if command_timeout is None:  # a hung cell is found by the loop, well inside the trial's own timeout
        command_timeout = min(DEFAULT_COMMAND_TIMEOUT_S, min(timeout_of(t) for t in trials) / 4)
    settings = dataclasses.replace(settings, command_timeout_s=command_timeout)
    fingerprint = {**bench_options(spec, dry_run=dry_run, trial_timeout_s=trial_timeout, command_timeout_s=command_timeout),
                   **{f"{name} file": digest for name, digest in settings.digests().items()}}
    book, finished = Journal.open(journal_path, fingerprint, resume=resume)
    if resume:
        console.print(f"resuming from [bold]{journal_path}[/]: {len(finished)} of {len(trials)} trials finished",
                      soft_wrap=True)
    trial_fn = synthetic_trial if dry_run else run_trial
    expected = statistics.median(expected_trial_s(t, cubes=cubes, dry_run=dry_run) for t in trials)

    from wsort.bench.memory import MemoryTrace

    memory = MemoryTrace()
    memory.sample()
    with tempfile.TemporaryDirectory(prefix="wsort-bench-") as tmp:
        t0 = time.perf_counter()
        try:
            with interrupts_raise():
                try:
                    executor = _executor(cluster, scheduler_file, n_jobs)
                    with executor:
                        results = _run_with_progress(trials, finished, settings, trial_fn, executor, timeout_of,
                                                     expected, book, spec.planners[0], memory)
                        workers = executor.workers()
                finally:
                    book.close()
        except BenchInterrupted as exc:
            raise _interrupted(exc, book.path, len(trials)) from None
        wall_time_s = time.perf_counter() - t0
        aggregates = aggregate(results)
        pngs: list[Path] = []
        if plots is not None:
            log_result = next((r for r in results if r.trial == log_trial and r.joint_log_csv), None)
            log_path = Path(tmp) / "joint_log.csv"
            if log_result is not None and log_result.joint_log_csv is not None:
                log_path.write_text(log_result.joint_log_csv, encoding="utf-8")
            pngs = write_plots(results, plots, joint_log=log_path if log_result else None,
                               joint_log_trial=log_trial, velocity_limits=cell.limits.velocity)

    wall = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"), "jobs": n_jobs,
            "executor": executor.describe(), "workers": workers, "resumed_trials": len(finished),
            "wall_time_s": round(wall_time_s, 2), "parent_memory_mib": memory.summary(),
            "outputs": {"out": str(out), "report": str(report) if report else None,
                        "plots": [str(p) for p in pngs]}}
    doc = bench_document(spec, results, aggregates, wall, dry_run=dry_run, trial_timeout_s=trial_timeout,
                         command_timeout_s=command_timeout)
    write_yaml(out, doc, header="wsort bench: every trial and the aggregates (physics-scored)\n"
                                "keys named 'wall' hold what varies between identical runs (wall clock, jobs, date)")
    if report is not None:
        folder = report.parent.resolve()
        atomic_write_text(report, markdown_report(spec, results, aggregates, wall_time_s=wall_time_s, jobs=workers,
                                                  plots=[p.resolve() for p in pngs], relative_to=folder,
                                                  dry_run=dry_run, executor=executor.describe()))
    book.remove()  # its trials are in the outputs now
    _summary(aggregates, results, dry_run=dry_run)
    if spec.faults:
        _fault_summary(results)
    mem = memory.summary()
    console.print(f"bench process memory: {mem['start']} MiB at the start, {mem['after_10pct']} after the first tenth "
                  f"of the trials, {mem['end']} at the end (peak {mem['peak']})", highlight=False, soft_wrap=True)
    console.print(f"wrote [bold]{out}[/]" + (f", {report}" if report else "")
                  + (f", {len(pngs)} plots in {plots}" if plots is not None else "")
                  + f" ({wall_time_s:.0f} s wall, {workers} workers, {executor.describe()})")
    raise typer.Exit(1 if any(r.failed for r in results) else 0)


def _executor(cluster: str | None, scheduler_file: Path | None, jobs: int) -> TrialExecutor:
    """The local pool, or a Dask executor for ``--cluster`` / ``--scheduler-file``."""
    from wsort.bench import LocalPoolExecutor

    if cluster is None and scheduler_file is None:
        return LocalPoolExecutor(jobs=jobs)
    from wsort.bench.dask_cluster import DaskExecutor

    return DaskExecutor(address=cluster, scheduler_file=str(scheduler_file) if scheduler_file else None,
                        local_workers=jobs)


def _interrupted(exc: BaseException, journal: Path, total: int) -> typer.Exit:
    """The one line of an interrupted bench, and its exit (128 + the signal)."""
    from wsort.bench import BenchInterrupted
    from wsort.cli.app import err_console

    assert isinstance(exc, BenchInterrupted)
    kept = max(0, sum(1 for _ in journal.open("rb")) - 1) if journal.exists() else 0
    err_console.print(f"[bold red]interrupted[/] by {exc.name}: {kept} of {total} trials finished, kept in {journal}; "
                      "run the same command with --resume to continue", highlight=False, soft_wrap=True)
    return typer.Exit(exc.exit_code)


def _run_with_progress(trials: Sequence[Trial], finished: Mapping[Trial, TrialResult], settings: TrialSettings,
                       trial_fn: TrialFn, executor: TrialExecutor, timeout_of: Callable[[Trial], float],
                       expected_s: float, journal: Journal, ratio_planner: str,
                       memory: MemoryTrace | None = None) -> tuple[TrialResult, ...]:
    """Run the trials under a progress bar; print each failure as it arrives.

    The bar shows trials done, failed and remaining, the ETA, the median ratio (task time / lower bound) of
    ``ratio_planner``'s successful trials so far and, on a cluster, its number of workers.
    """
    from wsort.bench import run_trials

    on_cluster = executor.describe() != "local pool"
    ratios = sorted(r.ratio for r in finished.values() if r.trial.planner == ratio_planner and not r.failed)
    failed = sum(r.failed for r in finished.values())
    columns = (TextColumn("[bold]bench[/]"), BarColumn(), MofNCompleteColumn(), TextColumn("done"),
               TextColumn("{task.fields[failed]}"), TextColumn("{task.fields[left]} left"), TimeElapsedColumn(), TextColumn("ETA"),
               TimeRemainingColumn(), TextColumn("{task.fields[ratio]}"), TextColumn("{task.fields[workers]}"),
               TextColumn("{task.description}"))

    def fields() -> dict[str, Any]:
        median = ratios[len(ratios) // 2] if len(ratios) % 2 else (
            (ratios[len(ratios) // 2 - 1] + ratios[len(ratios) // 2]) / 2 if ratios else None)
        return {"failed": f"[red]{failed} failed[/]" if failed else "0 failed",
                "ratio": f"median {ratio_planner}/bound {median:.3f}" if median is not None else "",
                "workers": f"{executor.workers()} workers" if on_cluster else ""}

    with Progress(*columns, console=console, transient=True) as progress:
        task = progress.add_task("", total=len(trials), completed=len(finished), left=len(trials) - len(finished),
                                 **fields())

        def on_result(res: TrialResult) -> None:
            from wsort.bench.interrupt import raise_if_interrupted

            nonlocal failed
            raise_if_interrupted()  # a signal whose exception was swallowed where it landed
            if res.failed:
                failed += 1
                why = res.error or f"{res.sorted_count}/{res.cube_count} sorted"
                progress.console.print(f"[red]failed:[/] {res.trial.label}: {why}", highlight=False)
            elif res.trial.planner == ratio_planner and math.isfinite(res.ratio):
                bisect.insort(ratios, res.ratio)
            done = int(progress.tasks[0].completed) + 1
            if memory is not None:
                memory.sample()
            progress.update(task, advance=1, description=res.trial.label, left=len(trials) - done, **fields())

        def on_tick() -> None:
            progress.update(task, **fields())

        return run_trials(trials, trial_fn=trial_fn, settings=settings, executor=executor, timeout_s=timeout_of,
                          expected_s=expected_s, journal=journal, finished=finished, on_result=on_result,
                          on_tick=on_tick)


def _summary(aggregates: tuple[Aggregate, ...], results: tuple[TrialResult, ...], *, dry_run: bool = False) -> None:
    from wsort.bench.report import PLANNER_TITLES, headline
    from wsort.bench.spec import PLANNERS

    planners = [p for p in PLANNERS if any(a.planner == p for a in aggregates)]
    failed = sum(r.failed for r in results)
    t = Table(title=f"wsort bench: {len(results)} trials, "
                    + (f"[red]{failed} failed[/]" if failed else "[green]0 failed[/]")
                    + (" -- [bold]dry run: synthetic figures, not measurements[/]" if dry_run else ""))
    t.add_column("scenario")
    for p in planners:
        t.add_column(f"{PLANNER_TITLES[p]} [s]", justify="right")
    t.add_column("best bound [s]", justify="right")
    for p in planners:
        t.add_column(f"{PLANNER_TITLES[p]} / best", justify="right")
    t.add_column("its stops' bound [s]", justify="right")
    t.add_column("failed", justify="right")

    def num(v: float, d: int) -> str:
        return f"{v:.{d}f}" if math.isfinite(v) else "-"

    for h in headline(aggregates):
        t.add_row(h.scenario, *[num(h.time_s.get(p, math.nan), 2) for p in planners], num(h.lower_bound_best_s, 2),
                  *[num(h.ratio_best.get(p, math.nan), 3) for p in planners], num(h.lower_bound_s, 2),
                  f"{h.failures}/{h.count}")
    console.print(t)


def _fault_summary(results: tuple[TrialResult, ...]) -> None:
    """The faults table (:func:`wsort.bench.report.fault_rows`) on the terminal."""
    from wsort.bench.report import FAULT_COLUMNS, fault_rows

    t = Table(title="faults injected")
    for name in FAULT_COLUMNS:
        t.add_column(name, justify="left" if name in ("fault", "fates") else "right")
    for row in fault_rows(results):
        t.add_row(*row)
    console.print(t)
