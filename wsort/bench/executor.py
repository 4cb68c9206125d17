"""The small interface between the bench and whatever runs its trials: local processes or a Dask cluster.

:meth:`TrialExecutor.run` gets the jobs, the trial function and the shared
:class:`~wsort.bench.trial.TrialSettings`. Every executor gives the same guarantees:

- every job gets exactly one result through ``on_result``, in completion order (the bench puts them back in
  the trials' order, so the output does not depend on the executor or on parallelism);
- the per-trial timeout (:mod:`wsort.bench.guard`) holds in its workers;
- a worker that dies has its jobs run again elsewhere, at most :data:`WORKER_DEATH_ATTEMPTS` times per
  trial, then the trial is reported with :data:`~wsort.bench.attempt.WORKER_DIED`; a trial that raised or
  timed out is never run again;
- :meth:`TrialExecutor.close` (also on an exception such as an interrupt) stops its workers: none is left behind.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from types import TracebackType

from wsort.bench.attempt import Job
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings
from wsort.errors import WsortError

WORKER_DEATH_ATTEMPTS = 3  # runs of a trial whose worker died each time before it is reported (Dask's default
# distributed.scheduler.allowed-failures = 3 gives a cluster's batches 4 runs, then each trial of it 4 alone)
TICK_S = 0.5  # [s] how often a waiting executor calls ``on_tick`` (progress refresh; interrupts are seen sooner)


class ExecutorError(WsortError):
    """An executor cannot run trials at all (its workers cannot start, its cluster was lost)."""


class TrialExecutor(ABC):
    """Runs jobs on workers. Use as a context manager: leaving it stops every worker."""

    @abstractmethod
    def workers(self) -> int:
        """The number of workers now (processes; a cluster's may change while it runs)."""

    @abstractmethod
    def describe(self) -> str:
        """What runs the trials, for the report: ``"local pool"``, ``"dask tcp://host:8786"``."""

    @abstractmethod
    def run(self, jobs: Sequence[Job], *, trial_fn: TrialFn, settings: TrialSettings, expected_s: float,
            on_result: Callable[[TrialResult], None], on_tick: Callable[[], None] | None = None) -> None:
        """Run every job; call ``on_result`` once per job as its result arrives.

        Args:
            jobs: Distinct trials with their timeouts.
            trial_fn: ``(trial, settings) -> TrialResult``, a module-level function (workers import it by name).
            settings: Shared by every trial, sent to each worker once.
            expected_s: Expected wall time of one trial [s] (sizes the batches).
            on_result: Called in this thread with each result.
            on_tick: Called in this thread about every :data:`TICK_S` while waiting.
        """

    @abstractmethod
    def close(self) -> None:
        """Stop every worker this executor started, and release the cluster connection (idempotent)."""

    def __enter__(self) -> TrialExecutor:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()
