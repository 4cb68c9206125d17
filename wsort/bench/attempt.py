"""The one trial runner: what every executor's workers call, for one trial or a batch of them.

:func:`attempt` runs one :class:`Job` under its timeout (:func:`~wsort.bench.guard.call_with_timeout`) and
always returns a :class:`~wsort.bench.trial.TrialResult`: a trial that raises is a failed result carrying
``"ExceptionType: message"``, a trial that runs too long is a failed result carrying :func:`timeout_error`.
Neither is ever retried: they failed on their own merits. Only a worker that dies is retried, by its executor.
"""

from __future__ import annotations

import dataclasses
import logging
import os
import socket
import time
from collections.abc import Sequence
from dataclasses import dataclass

from wsort.bench.faults import check_fault
from wsort.bench.guard import call_with_timeout
from wsort.bench.spec import Trial
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings

log = logging.getLogger(__name__)

WORKER_DIED = "WorkerDied: the worker process died every time it ran this trial"
TIMEOUT_PREFIX = "TrialTimeout:"  # the error of every timed-out trial starts so


@dataclass(frozen=True)
class Job:
    """One trial to run, with its timeout.

    Attributes:
        trial: The trial.
        timeout_s: Wall-clock limit [s] (``None``: none).
    """

    trial: Trial
    timeout_s: float | None = None


def timeout_error(timeout_s: float) -> str:
    """The error of a trial stopped by its timeout (the same text on every executor)."""
    return f"{TIMEOUT_PREFIX} the trial ran longer than {timeout_s:g} s (--trial-timeout)"


def worker_name() -> str:
    """``host:pid`` of this process."""
    return f"{socket.gethostname()}:{os.getpid()}"


def attempt(trial_fn: TrialFn, job: Job, settings: TrialSettings) -> tuple[TrialResult, bool]:
    """Run one job in this process.

    Returns:
        The result, and whether the trial's thread is stuck (it timed out and did not stop: the caller should
        not run more trials in this process).
    """
    trial = job.trial
    t0 = time.perf_counter()

    def run() -> TrialResult:
        check_fault(trial, settings.faults or ())
        return trial_fn(trial, settings)

    def crashed(error: BaseException | str) -> TrialResult:
        return TrialResult.crashed(trial, error, wall_time_s=time.perf_counter() - t0, worker_pid=os.getpid())

    stuck = False
    try:
        outcome = call_with_timeout(run, job.timeout_s)
    except Exception as exc:  # a crashing trial is a result, not the end of the bench
        log.info("trial %s crashed: %s: %s", trial.label, type(exc).__name__, exc)
        result = crashed(exc)
    else:
        stuck = outcome.stuck
        if outcome.timed_out or outcome.value is None:
            log.info("trial %s timed out after %s s%s", trial.label, job.timeout_s, " (stuck)" if stuck else "")
            result = crashed(timeout_error(job.timeout_s or 0.0))
        elif outcome.value.trial != trial:
            result = crashed(f"ValueError: the trial function returned a result for {outcome.value.trial.label}")
        else:
            result = outcome.value
    return dataclasses.replace(result, worker_pid=os.getpid(), worker=worker_name()), stuck


def execute(trial_fn: TrialFn, trial: Trial, settings: TrialSettings, timeout_s: float | None = None) -> TrialResult:
    """Run one trial in this process; an exception or a timeout becomes a failed result."""
    return attempt(trial_fn, Job(trial, timeout_s), settings)[0]


def run_batch(trial_fn: TrialFn, jobs: Sequence[Job], settings: TrialSettings) -> tuple[TrialResult, ...]:
    """Run a batch of jobs one after the other in this process (a Dask task); one result per job, in order."""
    return tuple(attempt(trial_fn, job, settings)[0] for job in jobs)
