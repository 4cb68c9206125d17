"""``wsort bench --fault``: the simulated cell's faults on every trial (or one per trial), recorded per trial."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from wsort.bench import Trial, TrialResult, make_spec
from wsort.bench.journal import result_from_record, result_record
from wsort.bench.memory import MemoryTrace, rss_mb
from wsort.bench.report import fault_rows
from wsort.errors import InputError
from wsort.sim.faults import FAULTS

SCENARIOS = ("ABC", "BCD", "E", "random")
LIGHTING = ("neutral", "dim")


def _spec(**kw: str):  # type: ignore[no-untyped-def]
    args = {"scenarios": "random", "seeds": "0-199", "planners": "wsort,stop-and-go", **kw}
    return make_spec(known_scenarios=SCENARIOS, known_lighting=LIGHTING, fixed_scenarios=("ABC", "BCD", "E"), **args)


def test_random_fault_is_drawn_per_trial_the_same_for_every_planner() -> None:
    trials = _spec(faults="random").trials()
    by_seed: dict[int, set[tuple[str, ...]]] = {}
    for t in trials:
        assert len(t.faults) == 1 and t.faults[0] in FAULTS
        by_seed.setdefault(t.seed, set()).add(t.faults)
    assert all(len(f) == 1 for f in by_seed.values())  # both planners meet the same fault
    drawn = [next(iter(f))[0] for f in by_seed.values()]
    assert set(drawn) == set(FAULTS)  # 200 draws reach every fault
    assert _spec(faults="random").trials() == trials  # stable


def test_named_faults_go_on_every_trial_and_into_the_label() -> None:
    trials = _spec(faults="slip, bump,slip", seeds="0-1").trials()
    assert {t.faults for t in trials} == {("slip", "bump")}
    assert trials[0].label.endswith("+slip +bump")
    assert _spec(seeds="0").trials()[0].faults == ()


def test_unknown_fault_names_the_option() -> None:
    with pytest.raises(InputError, match=r"--fault: unknown fault 'glitch'.*or random"):
        _spec(faults="glitch")


def test_journal_round_trip_keeps_the_faults() -> None:
    t = Trial("random", 3, "neutral", "wsort", faults=("hang",))
    r = TrialResult(trial=t, success=False, sorted_count=1, cube_count=3, task_time_s=5.0, lower_bound_s=4.0,
                    lower_bound_best_s=3.9, lower_bound_search_s=3.9,
                    fates=("sorted", "stopped: the cell stopped answering", "stopped: the cell stopped answering"),
                    faults_injected=("hang: the cell stops answering",))
    assert result_from_record(yaml.safe_load(yaml.safe_dump(result_record(r)))) == r


def test_fault_rows_account_for_every_trial() -> None:
    ok = TrialResult(trial=Trial("random", 0, "neutral", "wsort", faults=("missing",)), success=False, sorted_count=2,
                     cube_count=3, fates=("sorted", "sorted", "missing: vanished"))
    short = TrialResult(trial=Trial("random", 1, "neutral", "wsort", faults=("missing",)), success=False,
                        sorted_count=2, cube_count=3, fates=("sorted", "sorted"))
    crashed = TrialResult.crashed(Trial("random", 2, "neutral", "wsort", faults=("missing",)), "RuntimeError: x")
    assert fault_rows([ok, short, crashed]) == [("missing", "3", "2/3", "4/6", "missing 1, sorted 4, errors 1")]


def test_memory_trace() -> None:
    m = MemoryTrace()
    for _ in range(11):
        m.sample()
    s = m.summary()
    assert s["samples"] == 11 and 10 < rss_mb() < 1e5
    assert s["peak"] >= s["end"] and s["growth_after_10pct"] == pytest.approx(s["end"] - s["after_10pct"], abs=0.11)


def test_cli_fault_with_dry_run_is_refused(run_cli: Callable[..., object], tmp_path: Path) -> None:
    r = run_cli("bench", "--dry-run", "--fault", "slip", "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 2 and "--fault" in r.err and len(r.err.strip().splitlines()) == 1  # type: ignore[attr-defined]


@pytest.mark.slow
def test_cli_bench_with_a_fault_records_it_and_every_fate(run_cli: Callable[..., object], tmp_path: Path) -> None:
    out = tmp_path / "b.yaml"
    r = run_cli("bench", "--scenarios", "ABC", "--seeds", "0", "--planners", "wsort", "--fault", "missing",
                "--jobs", "1", "--out", out, "--report", tmp_path / "b.md")
    assert r.exit_code == 1, r.output  # type: ignore[attr-defined]  # a cube vanished: not every cube sorted
    doc = yaml.safe_load(out.read_text())
    (trial,) = doc["trials"]
    assert trial["faults"] == ["missing"] and trial["faults_injected"][0].startswith("missing: ")
    assert sorted(f.split(":")[0] for f in trial["fates"]) == ["missing", "sorted", "sorted"]
    assert doc["options"]["faults"] == ["missing"]
    assert doc["wall"]["parent_memory_mib"]["samples"] == 2
    assert "## Faults" in (tmp_path / "b.md").read_text()
    assert "faults injected" in r.output  # type: ignore[attr-defined]


@pytest.mark.slow
def test_cli_bench_hang_is_found_by_the_loop_not_the_trial_timeout(run_cli: Callable[..., object], tmp_path: Path) -> None:
    """A hung cell is the loop's to notice (its command timeout, a quarter of the trial's by default): the trial
    ends with every cube's fate, not as a timed-out trial without any."""
    out = tmp_path / "b.yaml"
    r = run_cli("bench", "--scenarios", "ABC", "--seeds", "0", "--planners", "wsort", "--fault", "hang",
                "--trial-timeout", "200", "--command-timeout", "3", "--jobs", "1", "--out", out, "--report", tmp_path / "b.md")
    assert r.exit_code == 1, r.output  # type: ignore[attr-defined]
    doc = yaml.safe_load(out.read_text())
    (trial,) = doc["trials"]
    assert trial["error"] is None, trial["error"]
    assert doc["options"]["command_timeout_s"] == 3.0
    fates = [f.split(":")[0] for f in trial["fates"]]
    assert fates.count("sorted") >= 1 and "stopped" in fates and len(fates) == 3


@pytest.mark.slow
def test_cli_bench_jam_counts_the_retried_release(run_cli: Callable[..., object], tmp_path: Path) -> None:
    """A tool that did not let go is closed and opened again: every cube sorted, and the retry is counted per
    trial, per aggregate and in the report's cube table."""
    out, md = tmp_path / "b.yaml", tmp_path / "b.md"
    r = run_cli("bench", "--scenarios", "random", "--seeds", "2", "--cubes", "2", "--planners", "wsort", "--fault",
                "jam", "--jobs", "1", "--out", out, "--report", md)
    assert r.exit_code == 0, r.output  # type: ignore[attr-defined]
    doc = yaml.safe_load(out.read_text())
    (trial,) = doc["trials"]
    assert trial["release_retries"] == 1 and trial["sorted"] == trial["cubes"] == 2
    assert [a["release_retries"] for a in doc["aggregates"] if a["planner"] == "wsort"][0] == 1
    assert "releases retried" in md.read_text()
