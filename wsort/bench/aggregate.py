"""Aggregates of bench trials per (scenario, planner): counts, failures and the statistics of the figures.

Task time and ratio statistics are over the *successful* trials only (a run that left a cube behind is not a
faster run), and the failures are counted beside them. ``p95`` is the linear-interpolation percentile
(numpy's default): with sorted values ``x[0..n-1]``, ``p95 = x[k] + f (x[k+1] - x[k])`` where ``k + f = 0.95 (n - 1)``.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from wsort.bench.spec import DEFAULT_ROBOT, PLANNERS
from wsort.bench.trial import TrialResult, rounded

ALL_SCENARIOS = "all"  # the scenario name of the aggregate over every scenario


@dataclass(frozen=True)
class Stats:
    """Summary statistics of one figure (``nan`` everywhere when there are no values).

    Attributes:
        n: Number of values.
        mean: Arithmetic mean.
        median: 50th percentile.
        p95: 95th percentile (linear interpolation).
        worst: The largest value.
    """

    n: int
    mean: float
    median: float
    p95: float
    worst: float

    @classmethod
    def of(cls, values: Sequence[float]) -> Stats:
        vals = sorted(v for v in values if math.isfinite(v))
        if not vals:
            return cls(0, math.nan, math.nan, math.nan, math.nan)
        return cls(len(vals), statistics.fmean(vals), percentile(vals, 50), percentile(vals, 95), vals[-1])

    def to_yaml(self, digits: int = 4) -> dict[str, float | None]:
        return {"mean": rounded(self.mean, digits), "median": rounded(self.median, digits), "p95": rounded(self.p95, digits),
                "worst": rounded(self.worst, digits)}


def percentile(values: Sequence[float], q: float) -> float:
    """The ``q``-th percentile (0-100) of ``values`` by linear interpolation between closest ranks."""
    vals = sorted(values)
    if not vals:
        return math.nan
    pos = (len(vals) - 1) * q / 100.0
    k = math.floor(pos)
    f = pos - k
    return vals[k] if k + 1 >= len(vals) else vals[k] + f * (vals[k + 1] - vals[k])


@dataclass(frozen=True)
class Aggregate:
    """The trials of one (scenario, planner).

    Attributes:
        scenario: Scenario name, or :data:`ALL_SCENARIOS`.
        planner: Planner name.
        count: Trials.
        failures: Trials that crashed or left a cube unsorted.
        errors: Trials that crashed (raised).
        task_time_s: Task time of the successful trials [s].
        ratio: Task time / lower bound of the successful trials.
        lower_bound_s: Lower bound of the successful trials' own stops [s].
        ratio_best: Task time / the task's best lower bound of the successful trials (the headline figure).
        lower_bound_best_s: The tasks' best lower bound [s].
        detection_error_mean_mm: Mean detection error over every detected cube [mm].
        detection_error_max_mm: Largest detection error [mm].
        planning_ms_per_pick: Planning time per pick [ms] (wall clock).
        wall_time_s: Wall time per trial [s].
        real_time_factor: Simulated per wall-clock seconds, per trial.
        cubes: Cubes in the trials, and ``sorted``: those on the pad of their colour at the end.
        deferrals: Picks put behind the others, over every trial.
        pushes: Singulation pushes, over every trial.
        release_retries: Releases at which the tool did not let go and was closed and opened again.
        fates_complete: Trials whose fate list has one entry per cube (crashed trials have none).
    """

    scenario: str
    planner: str
    count: int
    failures: int
    errors: int
    task_time_s: Stats
    ratio: Stats
    lower_bound_s: Stats
    ratio_best: Stats
    lower_bound_best_s: Stats
    detection_error_mean_mm: float
    detection_error_max_mm: float
    planning_ms_per_pick: Stats
    wall_time_s: Stats
    real_time_factor: Stats
    cubes: int = 0
    sorted: int = 0
    deferrals: int = 0
    pushes: int = 0
    release_retries: int = 0
    fates_complete: int = 0

    @property
    def success_rate(self) -> float:
        return (self.count - self.failures) / self.count if self.count else math.nan

    @classmethod
    def of(cls, scenario: str, planner: str, results: Sequence[TrialResult]) -> Aggregate:
        ok = [r for r in results if not r.failed]
        det = [e for r in results for e in r.detection_error_mm]
        return cls(
            scenario=scenario, planner=planner, count=len(results), failures=sum(r.failed for r in results),
            errors=sum(r.error is not None for r in results),
            task_time_s=Stats.of([r.task_time_s for r in ok]), ratio=Stats.of([r.ratio for r in ok]),
            lower_bound_s=Stats.of([r.lower_bound_s for r in ok]),
            ratio_best=Stats.of([r.ratio_best for r in ok]),
            lower_bound_best_s=Stats.of([r.lower_bound_best_s for r in ok]),
            detection_error_mean_mm=statistics.fmean(det) if det else math.nan,
            detection_error_max_mm=max(det) if det else math.nan,
            planning_ms_per_pick=Stats.of([r.planning_ms_per_pick for r in results if r.error is None]),
            wall_time_s=Stats.of([r.wall_time_s for r in results]),
            real_time_factor=Stats.of([r.real_time_factor for r in results if r.error is None]),
            cubes=sum(r.cube_count for r in results), sorted=sum(r.sorted_count for r in results),
            deferrals=sum(r.deferrals for r in results), pushes=sum(r.pushes for r in results),
            release_retries=sum(r.release_retries for r in results),
            fates_complete=sum(r.cube_count > 0 and len(r.fates) == r.cube_count for r in results))

    def to_yaml(self) -> dict[str, Any]:
        """Plain data: deterministic figures, then the wall-clock ones under ``wall``."""
        return {
            "scenario": self.scenario, "planner": self.planner, "count": self.count, "failures": self.failures,
            "errors": self.errors, "success_rate": rounded(self.success_rate, 4),
            "cubes": self.cubes, "sorted": self.sorted, "deferrals": self.deferrals, "pushes": self.pushes,
            "release_retries": self.release_retries, "fates_complete": self.fates_complete,
            "task_time_s": self.task_time_s.to_yaml(), "ratio": self.ratio.to_yaml(),
            "lower_bound_s": {"mean": rounded(self.lower_bound_s.mean, 4)},
            "ratio_best": self.ratio_best.to_yaml(),
            "lower_bound_best_s": {"mean": rounded(self.lower_bound_best_s.mean, 4)},
            "detection_error_mm": {"mean": rounded(self.detection_error_mean_mm, 3), "max": rounded(self.detection_error_max_mm, 3)},
            "wall": {"planning_ms_per_pick": {"median": rounded(self.planning_ms_per_pick.median, 2),
                                              "p95": rounded(self.planning_ms_per_pick.p95, 2)},
                     "wall_time_s": {"mean": rounded(self.wall_time_s.mean, 3), "worst": rounded(self.wall_time_s.worst, 3)},
                     "real_time_factor": {"mean": rounded(self.real_time_factor.mean, 3)}},
        }


def scenario_label(result: TrialResult) -> str:
    """A trial's scenario as the tables name it: ``ABC``, or ``ABC ur5`` for a robot other than the default."""
    t = result.trial
    return t.scenario if t.robot == DEFAULT_ROBOT else f"{t.scenario} {t.robot}"


def aggregate(results: Sequence[TrialResult]) -> tuple[Aggregate, ...]:
    """Aggregates per (scenario, planner) in order of first appearance, then per planner over every scenario.

    The over-every-scenario rows (scenario :data:`ALL_SCENARIOS`) are added only with more than one scenario.
    """
    scenarios = list(dict.fromkeys(scenario_label(r) for r in results))
    planners = [p for p in PLANNERS if any(r.trial.planner == p for r in results)]
    planners += sorted({r.trial.planner for r in results} - set(planners))
    out = []
    for scenario in scenarios:
        for planner in planners:
            group = [r for r in results if scenario_label(r) == scenario and r.trial.planner == planner]
            if group:
                out.append(Aggregate.of(scenario, planner, group))
    if len(scenarios) > 1:
        for planner in planners:
            out.append(Aggregate.of(ALL_SCENARIOS, planner, [r for r in results if r.trial.planner == planner]))
    return tuple(out)
