"""``wsort bench``: option parsing, aggregation math, the parallel runner (determinism, crashing trials) and the CLI."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from wsort.bench import (
    FAULT_ENV,
    WORKER_DIED,
    BenchSpec,
    Stats,
    Trial,
    TrialResult,
    TrialSettings,
    aggregate,
    execute,
    format_seeds,
    headline,
    make_spec,
    markdown_report,
    parse_faults,
    parse_seeds,
    percentile,
    run_trials,
    strip_wall,
    synthetic_trial,
)
from wsort.errors import InputError

SCENARIOS = ("ABC", "BCD", "E", "random")
LIGHTING = ("neutral", "warm", "cold", "dim")


def fake_trial(trial: Trial, settings: TrialSettings) -> TrialResult:
    """A fast injected trial function (module level: it is pickled by name into spawned workers)."""
    if trial.seed == 13:
        raise ZeroDivisionError("seed 13 is unlucky")
    return synthetic_trial(trial, settings)


# ------------------------------------------------------------------------------------------- parsing


@pytest.mark.parametrize(("text", "seeds"), [("0-4", (0, 1, 2, 3, 4)), ("0-4,7", (0, 1, 2, 3, 4, 7)), ("3", (3,)),
                                             ("7, 2-3 ,2", (2, 3, 7)), ("5-5", (5,))])
def test_parse_seeds(text: str, seeds: tuple[int, ...]) -> None:
    assert parse_seeds(text) == seeds
    assert parse_seeds(format_seeds(seeds)) == seeds


@pytest.mark.parametrize("text", ["", ",", "a", "4-2", "-3", "1-b", "0-4;7"])
def test_parse_seeds_rejects(text: str) -> None:
    with pytest.raises(InputError, match="--seeds"):
        parse_seeds(text)


def test_format_seeds() -> None:
    assert format_seeds((0, 1, 2, 3, 7, 9, 10)) == "0-3,7,9-10"
    assert format_seeds(()) == ""


def _spec(**kw: str) -> BenchSpec:
    args = {"scenarios": "ABC,BCD,E,random", "seeds": "0-2", **kw}
    return make_spec(known_scenarios=SCENARIOS, known_lighting=LIGHTING, **args)  # type: ignore[arg-type]


@pytest.mark.parametrize(("kw", "option"), [({"scenarios": "ABC,XYZ"}, "--scenarios"), ({"lighting": "neon"}, "--lighting"),
                                            ({"planners": "wsort,rrt"}, "--planners"), ({"seeds": "x"}, "--seeds"),
                                            ({"moveit_seeds": "5"}, "--moveit-seeds"), ({"scenarios": ""}, "--scenarios")])
def test_make_spec_names_the_bad_option(kw: dict[str, str], option: str) -> None:
    with pytest.raises(InputError, match=option):
        _spec(**kw)


def test_spec_trials_order_and_moveit_subset() -> None:
    spec = _spec(lighting="warm,neutral", planners="moveit-defaults,wsort")
    assert spec.planners == ("wsort", "moveit-defaults")  # table order, whatever the order given
    assert spec.moveit_seeds == (0,)  # default: the first seed only
    trials = spec.trials()
    assert len(trials) == 4 * 2 * (3 + 1)
    assert trials[:4] == (Trial("ABC", 0, "warm", "wsort"), Trial("ABC", 0, "warm", "moveit-defaults"),
                          Trial("ABC", 1, "warm", "wsort"), Trial("ABC", 2, "warm", "wsort"))
    assert _spec(moveit_seeds="all").moveit_seeds == (0, 1, 2)
    assert _spec(planners="wsort").moveit_seeds == ()


def test_parse_faults() -> None:
    faults = parse_faults("ABC:3, random:0:stop-and-go,E:1:exit,BCD:2:wsort:hang")
    assert [(f.scenario, f.seed, f.planner, f.action) for f in faults] == [
        ("ABC", 3, None, "raise"), ("random", 0, "stop-and-go", "raise"), ("E", 1, None, "exit"),
        ("BCD", 2, "wsort", "hang")]
    with pytest.raises(InputError, match=FAULT_ENV):
        parse_faults("ABC")


# ------------------------------------------------------------------------------------------- aggregation


def test_percentile_matches_numpy() -> None:
    np = pytest.importorskip("numpy")
    vals = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6, 5.0]
    for q in (0, 50, 95, 100):
        assert percentile(vals, q) == pytest.approx(float(np.percentile(vals, q)))
    assert math.isnan(percentile([], 50))


def _res(scenario: str, planner: str, seed: int, task: float, lb: float, *, ok: bool = True, error: str | None = None,
         det: tuple[float, ...] = (1.0,), best: float = math.nan) -> TrialResult:
    return TrialResult(trial=Trial(scenario, seed, "neutral", planner), success=ok and error is None, sorted_count=3,
                       cube_count=3, task_time_s=task, lower_bound_s=lb, lower_bound_best_s=best, picks=3,
                       detection_error_mm=det, error=error,
                       planning_ms=(3.0, 6.0, 9.0), sim_time_s=task, wall_time_s=2.0)


def test_aggregate_math() -> None:
    results = [_res("ABC", "wsort", s, t, 10.0, det=(s * 1.0, 2.0)) for s, t in enumerate([12.0, 14.0, 13.0, 20.0])]
    results.append(_res("ABC", "wsort", 4, 5.0, 10.0, ok=False))  # left a cube: not counted in the times
    results.append(_res("ABC", "wsort", 5, math.nan, math.nan, error="RuntimeError: boom"))
    results += [_res("E", "stop-and-go", 0, 30.0, 10.0), _res("E", "wsort", 0, 11.0, 10.0)]
    aggs = aggregate(results)
    assert [(a.scenario, a.planner) for a in aggs] == [("ABC", "wsort"), ("E", "wsort"), ("E", "stop-and-go"),
                                                        ("all", "wsort"), ("all", "stop-and-go")]
    a = aggs[0]
    assert (a.count, a.failures, a.errors) == (6, 2, 1)
    assert a.success_rate == pytest.approx(4 / 6)
    assert a.task_time_s == Stats(4, 14.75, 13.5, percentile([12, 13, 14, 20], 95), 20.0)
    assert a.task_time_s.p95 == pytest.approx(14.0 + 0.85 * 6.0)  # 0.95 * 3 = 2.85 -> x[2] + 0.85 (x[3] - x[2])
    assert a.ratio.mean == pytest.approx(1.475) and a.ratio.worst == pytest.approx(2.0)
    # every detected cube counts, failed trials' too: (0+2 + 1+2 + 2+2 + 3+2 + 1 + 1) / 10
    assert a.detection_error_mean_mm == pytest.approx(1.6) and a.detection_error_max_mm == 3.0
    assert a.planning_ms_per_pick.median == pytest.approx(6.0)  # 18 ms over 3 picks
    rows = headline(aggs)
    assert [h.scenario for h in rows] == ["ABC", "E", "all"]
    assert rows[1].ratio == {"wsort": pytest.approx(1.1), "stop-and-go": pytest.approx(3.0)}
    assert rows[1].lower_bound_s == pytest.approx(10.0)
    doc = aggs[0].to_yaml()
    assert doc["task_time_s"] == {"mean": 14.75, "median": 13.5, "p95": 19.1, "worst": 20.0}
    assert set(doc["wall"]) == {"planning_ms_per_pick", "wall_time_s", "real_time_factor"}


def test_report_lists_failures_and_subset() -> None:
    spec = _spec(scenarios="ABC", seeds="0-5", planners="wsort,moveit-defaults")
    results = [_res("ABC", "wsort", 0, 12.0, 10.0, best=8.0),
               _res("ABC", "wsort", 1, math.nan, math.nan, error="KeyError: 'x'"),
               _res("ABC", "moveit-defaults", 0, 140.0, 10.0, best=8.0)]
    text = markdown_report(spec, results, aggregate(results), wall_time_s=3.0, jobs=2)
    # times, the best bound and the ratios to it, then the bound of the trials' own stops and those ratios
    assert "| ABC | 12.00 | 140.00 | 8.00 | 1.500 | 17.500 | 10.00 | 1.200 | 14.000 | 1/3 |" in text
    assert "ran on seed 0 only" in text
    assert "`KeyError: 'x'`" in text


# ------------------------------------------------------------------------------------------- runner


def test_execute_turns_an_exception_into_a_failed_result() -> None:
    res = execute(fake_trial, Trial("ABC", 13, "neutral", "wsort"), TrialSettings())
    assert res.failed and res.error == "ZeroDivisionError: seed 13 is unlucky"
    assert res.worker_pid == os.getpid()


def test_runner_same_results_for_any_jobs_and_goes_on_after_a_crash() -> None:
    trials = make_spec(scenarios="ABC,random", seeds="11-14", planners="wsort,stop-and-go", known_scenarios=SCENARIOS,
                       known_lighting=LIGHTING).trials()
    seen: list[Trial] = []
    one = run_trials(trials, trial_fn=fake_trial, jobs=1)
    two = run_trials(trials, trial_fn=fake_trial, jobs=2, on_result=lambda r: seen.append(r.trial))
    assert [strip_wall(r.to_yaml()) for r in one] == [strip_wall(r.to_yaml()) for r in two]
    assert [r for r in one if not r.error] == [r for r in two if not r.error]  # equality ignores wall fields
    assert [r.trial for r in two] == list(trials)  # the trials' order, not completion order
    assert sorted(seen) == sorted(trials)
    assert {r.worker_pid for r in two} - {os.getpid()}  # ran in worker processes
    crashed = [r for r in two if r.error]
    assert [r.trial.seed for r in crashed] == [13] * 4
    assert all(r.error == "ZeroDivisionError: seed 13 is unlucky" and not r.success for r in crashed)
    assert all(r.success for r in two if r.trial.seed != 13)


def test_fault_injection_crosses_process_boundaries(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "E:1:stop-and-go,ABC:0:exit")
    trials = [Trial(s, seed, "neutral", p) for s in ("ABC", "E") for seed in (0, 1) for p in ("wsort", "stop-and-go")]
    results = run_trials(trials, trial_fn=synthetic_trial, jobs=2)
    by = {r.trial: r for r in results}
    injected = by[Trial("E", 1, "neutral", "stop-and-go")]
    assert injected.error is not None and injected.error.startswith("InjectedFault: injected by WSORT_BENCH_INJECT_FAULT")
    assert injected.worker_pid not in (0, os.getpid())  # raised inside a worker process
    for planner in ("wsort", "stop-and-go"):  # the worker died: found, reported, and the bench went on
        assert by[Trial("ABC", 0, "neutral", planner)].error == WORKER_DIED
    assert [r.trial for r in results if not r.failed] == [
        Trial("ABC", 1, "neutral", "wsort"), Trial("ABC", 1, "neutral", "stop-and-go"),
        Trial("E", 0, "neutral", "wsort"), Trial("E", 0, "neutral", "stop-and-go"), Trial("E", 1, "neutral", "wsort")]


# ------------------------------------------------------------------------------------------- CLI


def _load(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


def test_cli_dry_run_same_yaml_for_jobs_1_and_2(tmp_path: Path, run_cli: Callable[..., object],
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "random:1")
    docs = []
    for jobs in (1, 2):
        r = run_cli("bench", "--dry-run", "--scenarios", "ABC,random", "--seeds", "0-2", "--jobs", jobs,
                    "--out", tmp_path / f"b{jobs}.yaml", "--report", tmp_path / f"b{jobs}.md")
        assert r.exit_code == 1, r.output  # type: ignore[attr-defined]
        assert "failed: random seed 1 neutral wsort: InjectedFault" in r.output  # type: ignore[attr-defined]
        docs.append(_load(tmp_path / f"b{jobs}.yaml"))
    assert docs[0]["wall"]["jobs"] == 1 and docs[1]["wall"]["jobs"] == 2
    assert strip_wall(docs[0]) == strip_wall(docs[1])
    # ABC is fixed (the seed changes nothing): once per planner; random: 3 seeds x 2 planners + MoveIt on seed 0
    assert docs[0]["summary"] == {"trials": 10, "failed": 2, "errors": 2, "timed_out": 0}  # random seed 1: wsort, stop-and-go
    assert [t["seed"] for t in docs[0]["trials"] if t["scenario"] == "ABC"] == [0, 0, 0]
    report = (tmp_path / "b2.md").read_text()
    assert "## Headline" in report and "InjectedFault" in report


@pytest.mark.parametrize(("args", "option"), [(["--scenarios", "ABC,Q"], "--scenarios"), (["--lighting", "neon"], "--lighting"),
                                              (["--planners", "ompl"], "--planners"), (["--seeds", "9-1"], "--seeds"),
                                              (["--jobs", "0"], "--jobs")])
def test_cli_bad_option_is_one_line(run_cli: Callable[..., object], tmp_path: Path, args: list[str], option: str) -> None:
    r = run_cli("bench", "--dry-run", *args, "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 2  # type: ignore[attr-defined]
    err = r.err.strip()  # type: ignore[attr-defined]
    assert len(err.splitlines()) == 1 and option in err, err
    assert not (tmp_path / "b.yaml").exists()


# the CLI on a real trial, with its plots: tests/test_bench_cluster.py, on the local pool and on a LocalCluster


@pytest.mark.slow
def test_real_trials_identical_for_jobs_1_and_2() -> None:
    trials = [Trial("ABC", 0, "neutral", "wsort"), Trial("random", 1, "neutral", "wsort")]
    one, two = (run_trials(trials, jobs=j) for j in (1, 2))
    assert all(r.error is None for r in one + two), [r.error for r in one + two]
    assert [strip_wall(r.to_yaml()) for r in one] == [strip_wall(r.to_yaml()) for r in two]
