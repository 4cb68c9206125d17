"""``wsort bench --cluster``: a real Dask LocalCluster bound to 127.0.0.1 with 2 workers, never another address."""

from __future__ import annotations

import json
import os
import signal
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml

from wsort.bench import FAULT_ENV, Trial, TrialResult, TrialSettings, run_trials, strip_wall, synthetic_trial
from wsort.bench.dask_cluster import LOOPBACK, DaskExecutor

distributed = pytest.importorskip("distributed")

SLOW_TRIAL_S = 0.15  # [s] per trial of slow_trial: long enough to kill a worker while it runs one


def slow_trial(trial: Trial, settings: TrialSettings) -> TrialResult:
    """A synthetic trial that takes a while (module level: the workers import it by name)."""
    time.sleep(SLOW_TRIAL_S)
    return synthetic_trial(trial, settings)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """A LocalCluster of 2 single-thread worker processes; every server on 127.0.0.1."""
    import dask

    folder = tmp_path_factory.mktemp("dask")
    with dask.config.set({"temporary-directory": str(folder)}), distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host=LOOPBACK, dashboard_address=None,
            scheduler_kwargs={"dashboard_address": f"{LOOPBACK}:0"}, local_directory=str(folder),
            silence_logs=50) as lc:
        yield lc


def _worker_addresses(cluster: Any) -> list[str]:
    return list(cluster.scheduler_info["workers"])


def test_cluster_listens_on_loopback_only(cluster: Any) -> None:
    assert cluster.scheduler_address.startswith(f"tcp://{LOOPBACK}:")
    assert all(a.startswith(f"tcp://{LOOPBACK}:") for a in _worker_addresses(cluster))
    psutil = pytest.importorskip("psutil")
    pids = {os.getpid(), *(p.pid for p in psutil.Process().children(recursive=True))}
    ports = [c.laddr for c in psutil.net_connections("tcp") if c.status == psutil.CONN_LISTEN and c.pid in pids]
    assert ports and all(addr.ip == LOOPBACK for addr in ports), ports


def test_cli_same_bench_yaml_as_the_local_pool(cluster: Any, tmp_path: Path, run_cli: Callable[..., Any],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "random:1")
    docs = {}
    scheduler_file = tmp_path / "scheduler.json"
    scheduler_file.write_text(json.dumps({"address": cluster.scheduler_address}))
    for name, extra in (("pool", ["--jobs", "2"]), ("address", ["--cluster", cluster.scheduler_address]),
                        ("file", ["--scheduler-file", scheduler_file])):
        r = run_cli("bench", "--dry-run", "--scenarios", "ABC,random", "--seeds", "0-9", *extra,
                    "--out", tmp_path / f"{name}.yaml", "--report", tmp_path / f"{name}.md")
        assert r.exit_code == 1, r.output  # the injected fault
        docs[name] = yaml.safe_load((tmp_path / f"{name}.yaml").read_text())
    assert docs["pool"]["wall"]["executor"] == "local pool"
    assert docs["address"]["wall"]["executor"] == f"dask {cluster.scheduler_address}"
    assert docs["address"]["wall"]["workers"] == 2
    assert strip_wall(docs["address"]) == strip_wall(docs["pool"]) == strip_wall(docs["file"])
    assert docs["address"]["summary"]["trials"] == 24
    assert {t["wall"]["wall_time_s"] is not None for t in docs["address"]["trials"]} == {True}


def test_worker_killed_mid_run_its_trials_are_retried_elsewhere(cluster: Any) -> None:
    trials = [Trial("random", seed, "neutral", "wsort") for seed in range(16)]
    ref = [strip_wall(synthetic_trial(t, TrialSettings()).to_yaml()) for t in trials]
    arrivals: list[tuple[float, TrialResult]] = []
    killed: list[tuple[float, int]] = []
    with DaskExecutor(address=cluster.scheduler_address) as ex:
        pids = ex.client.run(os.getpid)
        assert len(pids) == 2

        def on_result(res: TrialResult) -> None:
            arrivals.append((time.monotonic(), res))
            if not killed:  # the first batch is back; both workers are busy with their next ones
                victim = next(p for p in pids.values() if p != res.worker_pid)
                os.kill(victim, signal.SIGKILL)
                killed.append((time.monotonic(), victim))

        out = run_trials(trials, trial_fn=slow_trial, executor=ex, expected_s=2.0, on_result=on_result)
        when, victim = killed[0]
        assert [strip_wall(r.to_yaml()) for r in out] == ref  # every trial accounted for, once
        assert len(arrivals) == len(trials)
        later = [r for t, r in arrivals if t > when]
        assert later and all(r.worker_pid != victim for r in later)
        assert all(r.worker_pid != victim for r in out)  # the victim's batch was run again elsewhere
        deadline = time.monotonic() + 30
        while ex.workers() < 2 and time.monotonic() < deadline:  # the nanny restarts it
            time.sleep(0.2)


def test_cli_hung_trial_is_timed_out_on_the_cluster(cluster: Any, tmp_path: Path, run_cli: Callable[..., Any],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "random:2:hang")
    r = run_cli("bench", "--dry-run", "--scenarios", "random", "--seeds", "0-5", "--planners", "wsort",
                "--trial-timeout", "0.5", "--cluster", cluster.scheduler_address,
                "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 1, r.output
    doc = yaml.safe_load((tmp_path / "b.yaml").read_text())
    assert doc["summary"] == {"trials": 6, "failed": 1, "errors": 1, "timed_out": 1}
    assert doc["trials"][2]["error"] == "TrialTimeout: the trial ran longer than 0.5 s (--trial-timeout)"


@pytest.mark.parametrize(("args", "option"), [(["--cluster", "local", "--scheduler-file", "s.json"], "--cluster"),
                                              (["--cluster", "tcp://127.0.0.1:8786", "--jobs", "2"], "--jobs"),
                                              (["--scheduler-file", "missing.json"], "--scheduler-file")])
def test_cli_bad_cluster_options_are_one_line(run_cli: Callable[..., Any], tmp_path: Path, args: list[str],
                                              option: str) -> None:
    r = run_cli("bench", "--dry-run", *args, "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 2
    err = r.err.strip()
    assert len(err.splitlines()) == 1 and option in err, err


@pytest.mark.slow
def test_cli_physics_trial_same_on_cluster_and_local_pool_with_plots(cluster: Any, tmp_path: Path,
                                                                    run_cli: Callable[..., Any]) -> None:
    """One real trial on each executor: the same figures, and the joint log comes back as data for the plot."""
    docs = []
    for name, extra in (("pool", ["--jobs", "1"]), ("cluster", ["--cluster", cluster.scheduler_address])):
        plots = tmp_path / f"plots-{name}"
        r = run_cli("bench", "--scenarios", "ABC", "--seeds", "0", "--planners", "wsort", *extra,
                    "--out", tmp_path / f"{name}.yaml", "--report", tmp_path / f"{name}.md", "--plots", plots)
        assert r.exit_code == 0, r.output
        for png in ("task_time.png", "ratio.png", "joint_velocity.png"):
            assert (plots / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
        assert "| ABC |" in (tmp_path / f"{name}.md").read_text()
        docs.append(yaml.safe_load((tmp_path / f"{name}.yaml").read_text()))
    (trial,) = docs[1]["trials"]
    assert trial["success"] and trial["error"] is None and trial["sorted"] == trial["cubes"] == 3
    assert trial["ratio"] >= 1.0 and trial["task_time_s"] >= trial["lower_bound_s"] > 0
    assert trial["wall"]["wall_time_s"] > 0 and trial["wall"]["planning_ms_per_pick"] > 0
    assert strip_wall(docs[0]) == strip_wall(docs[1])


def test_resume_on_the_cluster_runs_only_the_missing_trials(cluster: Any, tmp_path: Path) -> None:
    from wsort.bench import Journal

    trials = [Trial("random", seed, "neutral", p) for seed in range(5) for p in ("wsort", "stop-and-go")]
    ref = [synthetic_trial(t, TrialSettings()) for t in trials]
    book, _ = Journal.open(tmp_path / "j", {"k": 1}, resume=False)
    for r in ref[:3]:  # what an interrupted bench had journaled
        book.append(r)
    book.close()
    book, finished = Journal.open(tmp_path / "j", {"k": 1}, resume=True)
    ran: list[Trial] = []
    with DaskExecutor(address=cluster.scheduler_address) as ex:
        out = run_trials(trials, trial_fn=synthetic_trial, executor=ex, journal=book, finished=finished,
                         on_result=lambda r: ran.append(r.trial))
    book.close()
    assert sorted(ran) == sorted(trials[3:])
    assert [strip_wall(r.to_yaml()) for r in out] == [strip_wall(r.to_yaml()) for r in ref]
    _, journaled = Journal.open(tmp_path / "j", {"k": 1}, resume=True)
    assert sorted(journaled) == sorted(trials)
