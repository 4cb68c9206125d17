"""The bench's outputs: bench.yaml (every trial and the aggregates) and the markdown report.

Everything that differs between two identical benches -- the date, ``jobs``, wall times, real-time factors,
planning times (wall clock too) and output paths -- sits under keys named ``wall``, at the top level, in each
trial and in each aggregate; the rest of bench.yaml is identical for any ``--jobs``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wsort.bench.aggregate import ALL_SCENARIOS, Aggregate
from wsort.bench.attempt import TIMEOUT_PREFIX
from wsort.bench.spec import PLANNERS, BenchSpec, format_seeds
from wsort.bench.trial import TrialResult

BENCH_VERSION = 1
WALL_KEY = "wall"
PLANNER_TITLES = {"wsort": "wsort", "stop-and-go": "stop-and-go", "moveit-defaults": "MoveIt defaults"}


@dataclass(frozen=True)
class HeadlineRow:
    """One scenario of the headline table: mean task time of each planner and its mean ratio to the lower bound.

    Attributes:
        scenario: Scenario name, or :data:`~wsort.bench.aggregate.ALL_SCENARIOS`.
        time_s: Planner -> mean task time of its successful trials [s].
        ratio: Planner -> mean of task time / lower bound over its successful trials.
        lower_bound_s: Mean lower bound of the wsort trials (else of the first planner run) [s].
        failures: Failed trials of every planner.
        count: Trials of every planner.
    """

    scenario: str
    time_s: dict[str, float]
    ratio: dict[str, float]
    lower_bound_s: float
    failures: int
    count: int
    ratio_best: dict[str, float] = field(default_factory=dict)
    lower_bound_best_s: float = math.nan


def headline(aggregates: Sequence[Aggregate]) -> tuple[HeadlineRow, ...]:
    """The headline rows, one per scenario (the over-every-scenario row last)."""
    rows = []
    for scenario in dict.fromkeys(a.scenario for a in aggregates):
        group = {a.planner: a for a in aggregates if a.scenario == scenario}
        ref = group.get("wsort") or next(iter(group.values()))
        rows.append(HeadlineRow(scenario=scenario, time_s={p: a.task_time_s.mean for p, a in group.items()},
                                ratio={p: a.ratio.mean for p, a in group.items()}, lower_bound_s=ref.lower_bound_s.mean,
                                failures=sum(a.failures for a in group.values()),
                                count=sum(a.count for a in group.values()),
                                ratio_best={p: a.ratio_best.mean for p, a in group.items()},
                                lower_bound_best_s=ref.lower_bound_best_s.mean))
    return tuple(rows)


def bench_document(spec: BenchSpec, results: Sequence[TrialResult], aggregates: Sequence[Aggregate],
                   wall: dict[str, Any], *, dry_run: bool = False, trial_timeout_s: float | None = None,
                   command_timeout_s: float | None = None) -> dict[str, Any]:
    """bench.yaml as plain data.

    Args:
        spec: The options.
        dry_run: The trials were synthetic (:func:`~wsort.bench.trial.synthetic_trial`), not physics.
        trial_timeout_s: The ``--trial-timeout`` given [s] (``None``: the default per planner,
            :func:`~wsort.bench.budget.default_timeout_s`).
        results: Every trial, in the spec's order.
        aggregates: From :func:`~wsort.bench.aggregate.aggregate`.
        wall: What varies between identical runs: date, jobs, total wall time, output paths.
    """
    return {
        "version": BENCH_VERSION,
        "options": bench_options(spec, dry_run=dry_run, trial_timeout_s=trial_timeout_s,
                                 command_timeout_s=command_timeout_s),
        "summary": {"trials": len(results), "failed": sum(r.failed for r in results),
                    "errors": sum(r.error is not None for r in results),
                    "timed_out": sum(r.error is not None and r.error.startswith(TIMEOUT_PREFIX) for r in results)},
        "aggregates": [a.to_yaml() for a in aggregates],
        "trials": [r.to_yaml() for r in results],
        WALL_KEY: wall,
    }


def bench_options(spec: BenchSpec, *, dry_run: bool = False, trial_timeout_s: float | None = None,
                  command_timeout_s: float | None = None) -> dict[str, Any]:
    """The ``options`` of bench.yaml: what decides the results (the journal's fingerprint holds them too)."""
    doc = {**spec.to_yaml(), "dry_run": dry_run, "trial_timeout_s": trial_timeout_s}
    if command_timeout_s is not None:
        doc["command_timeout_s"] = command_timeout_s
    return doc


def strip_wall(doc: Any) -> Any:
    """A copy of a bench document without any ``wall`` key (what must be identical for any ``--jobs``)."""
    if isinstance(doc, dict):
        return {k: strip_wall(v) for k, v in doc.items() if k != WALL_KEY}
    if isinstance(doc, list):
        return [strip_wall(v) for v in doc]
    return doc


def markdown_report(spec: BenchSpec, results: Sequence[TrialResult], aggregates: Sequence[Aggregate], *,
                    wall_time_s: float, jobs: int, plots: Sequence[Path] = (), relative_to: Path | None = None,
                    dry_run: bool = False, executor: str | None = None) -> str:
    """The report: the headline table, the per-(scenario, planner) statistics, the failures, the plots.

    Args:
        dry_run: Say that the trials were synthetic, not physics.
        plots: PNG files to link.
        executor: What ran the trials (e.g. ``"dask local cluster"``), or ``None``.
        relative_to: Folder the report is written to (plot links are made relative to it).
    """
    planners = [p for p in PLANNERS if p in spec.planners]
    failed = [r for r in results if r.failed]
    lines = [
        "# wsort bench",
        "",
        f"{len(results)} trials: scenarios {', '.join(spec.scenarios)}; seeds {format_seeds(spec.seeds)}; "
        f"lighting {', '.join(spec.lighting)}; planners {', '.join(planners)}. "
        f"**{len(failed)} failed.** Wall time {wall_time_s:.0f} s with {jobs} worker process{'es' if jobs > 1 else ''}"
        + (f" ({executor})." if executor else "."),
        "",
        "Task time is simulated time from the first motion to the last release, scored in physics, under the same "
        "maximum joint speed and acceleration for every planner. The lower bound is, between consecutive gripper "
        "stops, the slowest joint's rest-to-rest bang-bang time at the full limits, plus the gripper's actuation "
        "time at each stop; each trial's ratio is its task time over the lower bound of its own stops. Times and "
        "ratios are means over the successful trials.",
        "",
    ]
    if dry_run:
        lines += ["**Dry run: synthetic trials (`--dry-run`), no physics -- these figures are not measurements.**", ""]
    if "moveit-defaults" in planners and tuple(spec.moveit_seeds) != tuple(spec.seeds):
        lines += [f"The MoveIt-defaults baseline (velocity and acceleration scaled by 0.1) costs about ten times the "
                  f"physics steps of a run, so it ran on seed{'s' if len(spec.moveit_seeds) > 1 else ''} "
                  f"{format_seeds(spec.moveit_seeds)} only; its columns are means over that subset.", ""]
    lines += ["## Headline", ""]
    head = ["scenario"] + [f"{PLANNER_TITLES[p]} [s]" for p in planners] + ["best bound [s]"]
    head += [f"{PLANNER_TITLES[p]} / best bound" for p in planners]
    head += ["bound of its stops [s]"] + [f"{PLANNER_TITLES[p]} / its stops" for p in planners] + ["failed"]
    lines += [_row(head), _row(["---"] + ["---:"] * (len(head) - 1))]
    for h in headline(aggregates):
        cells = [f"**{h.scenario}**" if h.scenario == ALL_SCENARIOS else h.scenario]
        cells += [_num(h.time_s.get(p, math.nan), 2) for p in planners] + [_num(h.lower_bound_best_s, 2)]
        cells += [_num(h.ratio_best.get(p, math.nan), 3) for p in planners] + [_num(h.lower_bound_s, 2)]
        cells += [_num(h.ratio.get(p, math.nan), 3) for p in planners] + [f"{h.failures}/{h.count}"]
        lines.append(_row(cells))
    lines += ["", "## Per scenario and planner", "",
              _row(["scenario", "planner", "trials", "failed", "success", "time mean [s]", "median", "p95", "worst",
                    "ratio mean", "median", "p95", "worst", "planning/pick median [ms]", "p95",
                    "detection mean [mm]", "max", "real-time factor"]),
              _row(["---", "---"] + ["---:"] * 16)]
    for a in aggregates:
        lines.append(_row([a.scenario, a.planner, str(a.count), str(a.failures), _pct(a.success_rate),
                           _num(a.task_time_s.mean, 2), _num(a.task_time_s.median, 2), _num(a.task_time_s.p95, 2),
                           _num(a.task_time_s.worst, 2), _num(a.ratio.mean, 3), _num(a.ratio.median, 3),
                           _num(a.ratio.p95, 3), _num(a.ratio.worst, 3), _num(a.planning_ms_per_pick.median, 1),
                           _num(a.planning_ms_per_pick.p95, 1), _num(a.detection_error_mean_mm, 2),
                           _num(a.detection_error_max_mm, 2), _num(a.real_time_factor.mean, 1)]))
    lines += ["", "## Cubes, deferrals and pushes", "",
              _row(["scenario", "planner", "cubes", "sorted", "deferrals", "pushes", "releases retried",
                    "fate lists complete"]),
              _row(["---", "---"] + ["---:"] * 6)]
    for a in aggregates:
        lines.append(_row([a.scenario, a.planner, str(a.cubes), f"{a.sorted} ({_pct(a.sorted / a.cubes if a.cubes else math.nan)})",
                           str(a.deferrals), str(a.pushes), str(a.release_retries), f"{a.fates_complete}/{a.count}"]))
    lines += ["", "## Failed trials", ""]
    if not failed:
        lines.append("None.")
    else:
        lines += [_row(["scenario", "seed", "lighting", "planner", "sorted", "error"]), _row(["---"] * 6)]
        for r in failed:
            why = r.error or ("not every cube sorted" + (f"; skipped: {'; '.join(r.skipped)}" if r.skipped else ""))
            lines.append(_row([r.trial.scenario, str(r.trial.seed), r.trial.lighting, r.trial.planner,
                               f"{r.sorted_count}/{r.cube_count}", f"`{why}`"]))
    if spec.faults:
        lines += ["", "## Faults", "",
                  "Faults injected into the simulated cell (`--fault " + ",".join(spec.faults) + "`): per fault, the "
                  "trials accounted for (a fate for every cube, or the error), the cubes sorted, and every cube's fate.",
                  "", _row(list(FAULT_COLUMNS)), _row(["---"] + ["---:"] * 3 + ["---"])]
        lines += [_row(list(r)) for r in fault_rows(results)]
    if plots:
        lines += ["", "## Plots", ""]
        for p in plots:
            link = p.relative_to(relative_to) if relative_to is not None and p.is_relative_to(relative_to) else p
            lines.append(f"![{p.stem}]({link.as_posix()})")
    return "\n".join(lines) + "\n"


FAULT_COLUMNS = ("fault", "trials", "accounted for", "cubes sorted", "fates")


def fault_rows(results: Sequence[TrialResult]) -> list[tuple[str, ...]]:
    """One row per fault (``none`` for trials without): trials, trials accounted for, cubes sorted, fate counts.

    A trial is accounted for when it has a fate for every cube, or an error that says why it has none.
    """
    import collections

    groups: dict[str, list[TrialResult]] = collections.defaultdict(list)
    for r in results:
        groups["+".join(r.trial.faults) or "none"].append(r)
    rows: list[tuple[str, ...]] = []
    for name, rs in sorted(groups.items()):
        ok = sum(1 for r in rs if r.error is not None or len(r.fates) == r.cube_count)
        fates = collections.Counter(f.split(":")[0] for r in rs for f in r.fates)
        errors = sum(r.error is not None for r in rs)
        text = ", ".join(f"{k} {v}" for k, v in sorted(fates.items())) + (f", errors {errors}" if errors else "")
        rows.append((name, str(len(rs)), f"{ok}/{len(rs)}",
                     f"{sum(r.sorted_count for r in rs)}/{sum(r.cube_count for r in rs)}", text))
    return rows


def _row(cells: Sequence[str]) -> str:
    return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"


def _num(value: float, digits: int) -> str:
    return f"{value:.{digits}f}" if math.isfinite(value) else "–"


def _pct(value: float) -> str:
    return f"{100 * value:.0f} %" if math.isfinite(value) else "–"
