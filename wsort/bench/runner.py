"""Run bench trials in parallel worker processes, each with its own headless PyBullet client.

Workers are started with the ``spawn`` context, so no simulator state is inherited: every PyBullet client is
created inside the worker that uses it. Results come back in the order of the trials given, never in
completion order, so the output does not depend on scheduling or on ``jobs``.

A trial that raises becomes a failed :class:`~wsort.bench.trial.TrialResult` carrying
``"ExceptionType: message"``; a worker process that dies (a simulator segfault) breaks the pool: the trials in
flight are then re-run one by one in fresh single-worker pools to find the culprit, which is reported as
failed, and the bench goes on with a new pool.
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from wsort.bench.faults import check_fault
from wsort.bench.spec import Trial
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings, run_trial

log = logging.getLogger(__name__)

MP_CONTEXT = "spawn"
WORKER_DIED = "WorkerDied: the worker process exited while running this trial"
_SINGLE_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def default_jobs() -> int:
    """The number of cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def execute(trial_fn: TrialFn, trial: Trial, settings: TrialSettings) -> TrialResult:
    """Run one trial in this process; an exception becomes a failed result (what each worker calls).

    The fault-injection hook (:func:`~wsort.bench.faults.check_fault`) runs here, inside the worker.
    """
    t0 = time.perf_counter()
    try:
        check_fault(trial)
        result = trial_fn(trial, settings)
    except Exception as exc:  # a crashing trial is a result, not the end of the bench
        log.info("trial %s crashed: %s: %s", trial.label, type(exc).__name__, exc)
        return TrialResult.crashed(trial, exc, wall_time_s=time.perf_counter() - t0, worker_pid=os.getpid())
    if result.trial != trial:
        return TrialResult.crashed(trial, f"ValueError: the trial function returned a result for {result.trial.label}",
                                   wall_time_s=time.perf_counter() - t0, worker_pid=os.getpid())
    return dataclasses.replace(result, worker_pid=os.getpid())


def run_trials(trials: Sequence[Trial], *, trial_fn: TrialFn = run_trial, settings: TrialSettings | None = None,
               jobs: int | None = None, on_result: Callable[[TrialResult], None] | None = None) -> tuple[TrialResult, ...]:
    """Run every trial in worker processes.

    Args:
        trials: The trials (distinct); results come back in this order.
        trial_fn: ``(trial, settings) -> TrialResult``, a module-level function (it is pickled by name).
        settings: Shared by every trial (default: :class:`TrialSettings`'s defaults).
        jobs: Worker processes (default: :func:`default_jobs`); the results do not depend on it.
        on_result: Called in this process with each result as it arrives (progress display).

    Returns:
        One result per trial, in the order of ``trials``.
    """
    if len(set(trials)) != len(trials):
        raise ValueError("run_trials: the trials are not distinct")
    settings = settings if settings is not None else TrialSettings()
    jobs = max(1, min(jobs if jobs is not None else default_jobs(), len(trials) or 1))
    done: dict[Trial, TrialResult] = {}

    def record(res: TrialResult) -> None:
        done[res.trial] = res
        if on_result is not None:
            on_result(res)

    queue = list(trials)
    while queue:
        suspects = _run_pool(queue, trial_fn, settings, jobs, record)
        for trial in suspects:  # the pool broke: find the trial that kills its worker
            log.info("worker died; re-running %s alone", trial.label)
            _run_pool([trial], trial_fn, settings, 1, record, died=True)
        queue = [t for t in queue if t not in done]
    return tuple(done[t] for t in trials)


def _run_pool(queue: Sequence[Trial], trial_fn: TrialFn, settings: TrialSettings, jobs: int,
              record: Callable[[TrialResult], None], died: bool = False) -> list[Trial]:
    """Run ``queue`` with at most ``jobs`` trials in flight; return the trials in flight when the pool broke.

    With ``died``, a broken pool is recorded as :data:`WORKER_DIED` for the (single) trial in flight.
    """
    ctx = multiprocessing.get_context(MP_CONTEXT)
    pending = iter(queue)
    running: dict[Future[TrialResult], Trial] = {}
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_init_worker) as pool:

        def submit() -> bool:
            trial = next(pending, None)
            if trial is None:
                return False
            running[pool.submit(execute, trial_fn, trial, settings)] = trial
            return True

        try:
            for _ in range(jobs):
                if not submit():
                    break
            while running:
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                broken: list[Trial] = []
                for fut in sorted(finished, key=lambda f: queue.index(running[f])):
                    trial = running.pop(fut)
                    try:
                        record(fut.result())
                    except BrokenProcessPool:
                        broken.append(trial)
                    except Exception as exc:  # e.g. the result could not be unpickled
                        record(TrialResult.crashed(trial, exc))
                if broken:
                    broken += list(running.values())
                    if died:
                        for trial in broken:
                            record(TrialResult.crashed(trial, WORKER_DIED))
                        return []
                    return sorted(broken, key=queue.index)
                for _ in finished:
                    submit()
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return []


def _init_worker() -> None:
    """One BLAS thread per worker: the workers already fill the cores."""
    for name in _SINGLE_THREAD_ENV:
        os.environ.setdefault(name, "1")
