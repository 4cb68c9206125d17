"""Run a bench's trials on an executor: resume from a journal, journal each result, account for every trial.

Results come back in the order of the trials given, never in completion order, so the output depends neither
on the executor (:mod:`wsort.bench.local_pool`, :mod:`wsort.bench.dask_cluster`) nor on parallelism. The
trials a journal already holds are not run again; every new result is appended to the journal the moment
it arrives, before anything else sees it.
"""

from __future__ import annotations

import dataclasses
import statistics
from collections.abc import Callable, Mapping, Sequence

from wsort.bench.attempt import Job
from wsort.bench.budget import expected_trial_s
from wsort.bench.executor import TrialExecutor
from wsort.bench.faults import faults_from_env
from wsort.bench.journal import Journal
from wsort.bench.local_pool import LocalPoolExecutor, default_jobs  # noqa: F401 - default_jobs re-exported
from wsort.bench.spec import Trial
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings, run_trial

Timeout = float | None | Callable[[Trial], float | None]


def run_trials(trials: Sequence[Trial], *, trial_fn: TrialFn = run_trial, settings: TrialSettings | None = None,
               jobs: int | None = None, executor: TrialExecutor | None = None, timeout_s: Timeout = None,
               expected_s: float | None = None, journal: Journal | None = None,
               finished: Mapping[Trial, TrialResult] | None = None,
               on_result: Callable[[TrialResult], None] | None = None,
               on_tick: Callable[[], None] | None = None) -> tuple[TrialResult, ...]:
    """Run every trial not finished yet.

    Args:
        trials: The trials (distinct); results come back in this order.
        trial_fn: ``(trial, settings) -> TrialResult``, a module-level function (workers import it by name).
        settings: Shared by every trial (default: :class:`TrialSettings`'s defaults). Its ``faults``, if
            ``None``, are read here from ``WSORT_BENCH_INJECT_FAULT``.
        jobs: Worker processes of the default executor, a :class:`~wsort.bench.local_pool.LocalPoolExecutor`
            (default :func:`default_jobs`); the results do not depend on it.
        executor: Where to run the trials instead (it is not closed here).
        timeout_s: Per-trial wall-clock limit [s]: one value, a function of the trial, or ``None`` for none.
        expected_s: Expected wall time of one trial [s], to size batches (default: from the planners).
        journal: Append every new result to it as it arrives.
        finished: Results already known (from a journal): those trials are not run again.
        on_result: Called in this process with each new result as it arrives (progress display).
        on_tick: Called about every half second while waiting (progress display).

    Returns:
        One result per trial, in the order of ``trials``.
    """
    if len(set(trials)) != len(trials):
        raise ValueError("run_trials: the trials are not distinct")
    settings = settings if settings is not None else TrialSettings()
    if settings.faults is None:
        settings = dataclasses.replace(settings, faults=faults_from_env())
    done: dict[Trial, TrialResult] = {t: r for t, r in (finished or {}).items() if t in set(trials)}
    todo = [t for t in trials if t not in done]

    def limit(trial: Trial) -> float | None:
        return timeout_s(trial) if callable(timeout_s) else timeout_s

    def record(res: TrialResult) -> None:
        if res.trial in done or res.trial not in wanted:
            raise RuntimeError(f"run_trials: an unexpected or second result for {res.trial.label}")
        if journal is not None:
            journal.append(res)
        done[res.trial] = res
        if on_result is not None:
            on_result(res)

    wanted = set(todo)
    if todo:
        expected = expected_s if expected_s is not None else statistics.median(expected_trial_s(t) for t in todo)
        jobs_list = [Job(t, limit(t)) for t in todo]
        if executor is not None:
            executor.run(jobs_list, trial_fn=trial_fn, settings=settings, expected_s=expected, on_result=record,
                         on_tick=on_tick)
        else:
            with LocalPoolExecutor(jobs=min(jobs or default_jobs(), len(todo))) as pool:
                pool.run(jobs_list, trial_fn=trial_fn, settings=settings, expected_s=expected, on_result=record,
                         on_tick=on_tick)
    missing = [t.label for t in trials if t not in done]
    if missing:
        raise RuntimeError(f"run_trials: no result for {len(missing)} trials: {', '.join(missing[:5])}")
    return tuple(done[t] for t in trials)
