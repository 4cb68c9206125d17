"""A bench that survives: per-trial timeouts, the journal, --resume, SIGINT/SIGTERM, a worker killed mid-run."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml

from wsort.bench import (
    FAULT_ENV,
    InputFile,
    Journal,
    LocalPoolExecutor,
    Trial,
    TrialResult,
    TrialSettings,
    TrialTimeout,
    call_with_timeout,
    execute,
    parse_faults,
    run_trials,
    strip_wall,
    synthetic_trial,
)
from wsort.bench.interrupt import BenchInterrupted, interrupts_raise
from wsort.bench.journal import result_from_record, result_record
from wsort.errors import ConfigError, InputError

psutil = pytest.importorskip("psutil")

SLOW_TRIAL_S = 0.15  # [s] per trial of slow_trial: long enough to kill a worker while it runs one


def slow_trial(trial: Trial, settings: TrialSettings) -> TrialResult:
    """A synthetic trial that takes a while (module level: workers import it by name)."""
    time.sleep(SLOW_TRIAL_S)
    return synthetic_trial(trial, settings)


def _trials(n: int) -> list[Trial]:
    return [Trial("random", seed, "neutral", "wsort") for seed in range(n)]


# ------------------------------------------------------------------------------------------- timeout guard


def test_call_with_timeout_stops_a_python_loop_and_is_not_swallowed_by_except_exception() -> None:
    caught: list[str] = []

    def spin() -> int:
        try:
            while True:
                time.sleep(0.005)
        except Exception:  # what a trial's own error handling looks like: it must not swallow the timeout
            caught.append("swallowed")
            return 0

    t0 = time.perf_counter()
    out = call_with_timeout(spin, 0.2)
    assert out.timed_out and not out.stuck and out.value is None
    assert 0.2 <= time.perf_counter() - t0 < 2.0
    assert caught == []
    assert call_with_timeout(lambda: 7, 5.0).value == 7
    with pytest.raises(ZeroDivisionError):
        call_with_timeout(lambda: 1 // 0, 5.0)
    assert issubclass(TrialTimeout, BaseException) and not issubclass(TrialTimeout, Exception)


def test_execute_records_a_hung_trial_as_timed_out() -> None:
    trial = Trial("ABC", 0, "neutral", "wsort")
    settings = TrialSettings(faults=parse_faults("ABC:0:hang"))
    res = execute(synthetic_trial, trial, settings, timeout_s=0.3)
    assert res.failed and res.error == "TrialTimeout: the trial ran longer than 0.3 s (--trial-timeout)"
    assert res.wall_time_s >= 0.3
    assert not execute(synthetic_trial, Trial("ABC", 1, "neutral", "wsort"), settings, timeout_s=0.3).failed


# ------------------------------------------------------------------------------------------- journal


def test_journal_records_round_trip_exactly() -> None:
    res = TrialResult(trial=Trial("random", 3, "dim", "stop-and-go"), success=False, sorted_count=2, cube_count=3,
                      task_time_s=1 / 3, lower_bound_s=math.nan, detection_error_mm=(0.1, 2 / 7), skipped=("red: x",),
                      error="KeyError: 'a'", wall_time_s=0.25, planning_ms=(1.5,), worker_pid=12, worker="h:12",
                      joint_log_csv="t,a,gripper\n0,1,2\n")
    back = result_from_record(json.loads(json.dumps(result_record(res))))
    assert json.dumps(result_record(back)) == json.dumps(result_record(res))  # every field (nan != nan for ==)
    assert back.to_yaml() == res.to_yaml() and back.joint_log_csv == res.joint_log_csv
    assert back.task_time_s == 1 / 3 and math.isnan(back.lower_bound_s) and back.detection_error_mm == (0.1, 2 / 7)


def test_journal_resume_drops_a_cut_line_and_refuses_another_bench(tmp_path: Path) -> None:
    path = tmp_path / "b.yaml.journal"
    fp = {"seeds": "0-3", "cell file": "abc"}
    book, done = Journal.open(path, fp, resume=False)
    assert done == {}
    results = [synthetic_trial(t, TrialSettings()) for t in _trials(3)]
    for r in results[:2]:
        book.append(r)
    book.close()
    with path.open("ab") as fh:  # a kill in the middle of writing the third line
        fh.write(json.dumps(result_record(results[2])).encode()[:40])
    with pytest.raises(InputError, match="pass --resume"):
        Journal.open(path, fp, resume=False)
    with pytest.raises(InputError, match=r"another bench \(it differs in: seeds\)"):
        Journal.open(path, {**fp, "seeds": "0-4"}, resume=True)
    book, done = Journal.open(path, fp, resume=True)
    assert list(done.values()) == results[:2]
    book.append(results[2])
    book.close()
    _, done = Journal.open(path, fp, resume=True)
    assert list(done.values()) == results
    path.write_text("not json\n")
    with pytest.raises(ConfigError, match="not a wsort bench journal"):
        Journal.open(path, fp, resume=True)


def test_run_trials_skips_finished_trials_and_journals_new_ones(tmp_path: Path) -> None:
    trials = _trials(6)
    ref = [synthetic_trial(t, TrialSettings()) for t in trials]
    book, _ = Journal.open(tmp_path / "j", {"k": 1}, resume=False)
    ran: list[Trial] = []
    out = run_trials(trials, trial_fn=synthetic_trial, jobs=2, journal=book, finished=dict(zip(trials[:4], ref[:4], strict=True)),
                     on_result=lambda r: ran.append(r.trial))
    book.close()
    assert sorted(ran) == sorted(trials[4:])
    assert list(out) == ref
    _, journaled = Journal.open(tmp_path / "j", {"k": 1}, resume=True)
    assert sorted(journaled) == sorted(trials[4:])


def test_input_files_travel_as_data(tmp_path: Path) -> None:
    vision = tmp_path / "my_vision.yaml"
    vision.write_text(Path("calib/vision.yaml").read_text())
    settings = TrialSettings.from_files(vision_path=vision)
    assert settings.vision == InputFile(str(vision), vision.read_text())
    assert settings.cell is not None and "robot:" in settings.cell.text
    from wsort.bench.inputs import load_inputs

    loaded = load_inputs(settings.cell, settings.vision, settings.calibration)
    assert loaded.cell is not None and loaded.cell.robot.name == "wx250s"
    assert loaded.vision is not None and "red" in loaded.vision.colors
    with pytest.raises(InputError, match="--vision: .*missing.yaml: file not found"):
        TrialSettings.from_files(vision_path=tmp_path / "missing.yaml")


# ------------------------------------------------------------------------------------------- local pool


def test_local_pool_worker_killed_mid_run_is_retried_and_accounted_for() -> None:
    trials = _trials(12)
    ref = [strip_wall(synthetic_trial(t, TrialSettings()).to_yaml()) for t in trials]
    pool = LocalPoolExecutor(jobs=2)
    killed: list[int] = []
    kill_time: list[float] = []
    arrivals: list[tuple[float, TrialResult]] = []

    def on_result(res: TrialResult) -> None:
        arrivals.append((time.monotonic(), res))
        if len(arrivals) == 2 and not killed:
            pid = res.worker_pid  # this worker is now running its next trial
            kill_time.append(time.monotonic())
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    with pool:
        out = run_trials(trials, trial_fn=slow_trial, executor=pool, expected_s=SLOW_TRIAL_S, on_result=on_result)
    assert [strip_wall(r.to_yaml()) for r in out] == ref  # every trial, none lost, none twice
    assert len(arrivals) == len(trials)
    after = [r for t, r in arrivals if t > kill_time[0]]
    assert after and all(r.worker_pid != killed[0] for r in after)  # retried elsewhere
    assert all(not psutil.pid_exists(p) or psutil.Process(p).status() == psutil.STATUS_ZOMBIE for p in killed)


# ------------------------------------------------------------------------------------------- CLI


def test_cli_hung_trial_is_timed_out_and_the_bench_goes_on(tmp_path: Path, run_cli: Callable[..., object],
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(FAULT_ENV, "random:1:hang")
    r = run_cli("bench", "--dry-run", "--scenarios", "random", "--seeds", "0-2", "--planners", "wsort",
                "--trial-timeout", "0.5", "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 1, r.output  # type: ignore[attr-defined]
    doc = yaml.safe_load((tmp_path / "b.yaml").read_text())
    assert doc["summary"] == {"trials": 3, "failed": 1, "errors": 1, "timed_out": 1}
    assert [t["error"] for t in doc["trials"]] == [None, "TrialTimeout: the trial ran longer than 0.5 s (--trial-timeout)",
                                                   None]
    assert doc["options"]["trial_timeout_s"] == 0.5
    assert not (tmp_path / "b.yaml.journal").exists()  # removed once bench.yaml is written


def test_cli_refuses_to_overwrite_an_interrupted_journal(tmp_path: Path, run_cli: Callable[..., object]) -> None:
    (tmp_path / "b.yaml.journal").write_text("{}\n")
    r = run_cli("bench", "--dry-run", "--seeds", "0", "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 2  # type: ignore[attr-defined]
    assert len(r.err.strip().splitlines()) == 1 and "pass --resume" in r.err  # type: ignore[attr-defined]
    assert (tmp_path / "b.yaml.journal").read_text() == "{}\n"


HANG_TIMEOUT_S = 1.5  # [s] the hung trials of the interrupt tests time out after this
BENCH_ARGS = ["bench", "--dry-run", "--scenarios", "ABC,random", "--seeds", "0-7", "--trial-timeout", str(HANG_TIMEOUT_S)]
HANGS = "random:3:wsort:hang,random:5:stop-and-go:hang"


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """bench.yaml of the interrupt tests' bench, run without interruption (local pool)."""
    folder = tmp_path_factory.mktemp("uninterrupted")
    env = {**os.environ, FAULT_ENV: HANGS}
    proc = subprocess.run([sys.executable, "-m", "wsort", *BENCH_ARGS, "--out", folder / "b.yaml", "--report",
                           folder / "b.md"], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1, proc.stderr  # the two hung trials fail
    return yaml.safe_load((folder / "b.yaml").read_text())


def _descendants(pid: int) -> list:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _gone(p: object) -> bool:
    try:
        return not p.is_running() or p.status() == psutil.STATUS_ZOMBIE  # type: ignore[attr-defined]
    except psutil.NoSuchProcess:
        return True


@pytest.mark.parametrize(("sig", "extra"), [(signal.SIGTERM, []), (signal.SIGINT, []),
                                            (signal.SIGTERM, ["--cluster", "local", "--jobs", "2"])],
                         ids=["SIGTERM-local-pool", "SIGINT-local-pool", "SIGTERM-dask-local-cluster"])
def test_interrupt_keeps_finished_trials_and_resume_gives_the_same_result(
        tmp_path: Path, uninterrupted: dict, sig: int, extra: list[str]) -> None:
    """Interrupted mid-run, then resumed; the cluster's bench resumes on the local pool (the journal does not
    depend on the executor, and a second LocalCluster start would double the test's time)."""
    if extra:
        pytest.importorskip("distributed")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {**os.environ, FAULT_ENV: HANGS, "TMPDIR": str(tmp)}
    out, journal = tmp_path / "b.yaml", tmp_path / "b.yaml.journal"
    base = [sys.executable, "-m", "wsort", *BENCH_ARGS, "--out", str(out), "--report", str(tmp_path / "b.md")]
    cmd = base + extra
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not journal.exists() or journal.read_text().count("\n") < 3):
        time.sleep(0.02)  # the quick trials are in; the hung ones are running
    kids = _descendants(proc.pid)
    assert kids, "the bench has no worker processes"
    t0 = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    stop_s = time.monotonic() - t0
    assert proc.returncode == 128 + sig, err
    assert f"interrupted by {signal.Signals(sig).name}" in err and "--resume" in err
    assert len(err.strip().splitlines()) == 1, err
    assert stop_s < 15, f"took {stop_s:.1f} s to stop"
    time.sleep(0.5)
    assert all(_gone(p) for p in kids), [p.pid for p in kids if not _gone(p)]
    assert list(tmp.iterdir()) == []  # no temporary folder left behind
    kept = journal.read_text().count("\n") - 1
    assert 2 <= kept < len(uninterrupted["trials"]) and not out.exists()

    resumed = subprocess.run([*base, "--resume"], env=env, capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 1, resumed.stderr
    assert f"{kept} of {len(uninterrupted['trials'])} trials finished" in " ".join(resumed.stdout.split())
    doc = yaml.safe_load(out.read_text())
    assert doc["wall"]["resumed_trials"] == kept
    assert strip_wall(doc) == strip_wall(uninterrupted)
    assert not journal.exists() and list(tmp.iterdir()) == []


def test_watchdog_thread_does_not_linger() -> None:
    before = threading.active_count()
    call_with_timeout(lambda: None, 1.0)
    assert threading.active_count() == before


class _SignalsItselfWhenCollected:
    """An object whose ``__del__`` sends this process a signal: its handler runs inside ``__del__``, where Python
    swallows the exception (what a Dask future's ``__del__`` did in CI when SIGTERM arrived)."""

    def __init__(self, sig: int) -> None:
        self.sig = sig

    def __del__(self) -> None:
        os.kill(os.getpid(), self.sig)
        for _ in range(1000):  # the handler runs at the next bytecode boundary of the main thread
            pass


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_swallowed_in_a_del_prints_nothing_and_is_raised_at_the_block_end(
        sig: int, monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[BaseException | None] = []  # what would be printed as "Exception ignored in ..."
    monkeypatch.setattr(sys, "unraisablehook", lambda info: seen.append(info.exc_value))
    hook = sys.unraisablehook
    handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    with pytest.raises(BenchInterrupted) as caught, interrupts_raise():
        _SignalsItselfWhenCollected(sig)  # collected at once: the signal lands in its __del__
    assert caught.value.signum == sig
    assert seen == []
    assert sys.unraisablehook is hook
    assert {s: signal.getsignal(s) for s in handlers} == handlers


def test_other_unraisable_exceptions_still_reach_the_hook(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[BaseException | None] = []
    monkeypatch.setattr(sys, "unraisablehook", lambda info: seen.append(info.exc_value))

    class Broken:
        def __del__(self) -> None:
            raise ValueError("broken __del__")

    with interrupts_raise():
        Broken()
    assert [type(e) for e in seen] == [ValueError]
