"""The default executor: worker processes on this machine, each with its own headless PyBullet client.

Workers are started with the ``spawn`` context, so no simulator state is inherited. Each gets batches of jobs
through a pipe and reports ``start`` before and ``result`` after every trial, so this process always knows which
trial a worker is running: when a worker dies, exactly that trial is run again on a fresh worker (at most
:data:`~wsort.bench.executor.WORKER_DEATH_ATTEMPTS` times) and the unstarted rest of its batch goes back to
the queue. A worker whose trial timed out but would not stop (:mod:`wsort.bench.guard`) exits after reporting
it; one that stops answering altogether is killed :data:`KILL_MARGIN_S` after its trial's timeout and grace.
Workers ignore SIGINT (a Ctrl-C reaches the whole process group; this process decides), and
:meth:`LocalPoolExecutor.close` terminates every worker still running.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import signal
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from typing import Any

from wsort.bench.attempt import WORKER_DIED, Job, attempt, timeout_error
from wsort.bench.budget import batch_size
from wsort.bench.executor import TICK_S, WORKER_DEATH_ATTEMPTS, ExecutorError, TrialExecutor
from wsort.bench.guard import STOP_GRACE_S
from wsort.bench.spec import Trial
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings

log = logging.getLogger(__name__)

MP_CONTEXT = "spawn"
KILL_MARGIN_S = 5.0  # [s] after a trial's timeout and the guard's grace, its silent worker is killed
JOIN_S = 2.0  # [s] a terminated worker gets this long to exit before it is killed
_SINGLE_THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def default_jobs() -> int:
    """The number of cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


@dataclass
class _Worker:
    """One worker process and what it is doing (this process's view)."""

    process: Any  # multiprocessing's SpawnProcess
    conn: Connection
    batch: deque[Job] = field(default_factory=deque)  # sent, no result yet (the first one may be running)
    started: float | None = None  # time.monotonic() when the first job of ``batch`` started
    ran_any: bool = False  # it has finished a trial


class LocalPoolExecutor(TrialExecutor):
    """Worker processes on this machine, started by :meth:`run` (the settings go to each as it starts).

    Args:
        jobs: Worker processes (default :func:`default_jobs`).
    """

    def __init__(self, jobs: int | None = None) -> None:
        self.jobs = max(1, jobs if jobs is not None else default_jobs())
        self._ctx: Any = multiprocessing.get_context(MP_CONTEXT)
        self._pool: list[_Worker] = []
        self._failed_starts = 0  # workers in a row that exited before running a trial

    def workers(self) -> int:
        return self.jobs

    def describe(self) -> str:
        return "local pool"

    def pids(self) -> list[int]:
        """Process ids of the running workers."""
        return [w.process.pid for w in self._pool if w.process.pid is not None]

    def run(self, jobs: Sequence[Job], *, trial_fn: TrialFn, settings: TrialSettings, expected_s: float,
            on_result: Callable[[TrialResult], None], on_tick: Callable[[], None] | None = None) -> None:
        queue: deque[Job] = deque(jobs)
        open_trials = {job.trial for job in jobs}
        deaths: dict[Trial, int] = {}
        n_workers = min(self.jobs, len(jobs))
        size = batch_size(len(jobs), n_workers, expected_s)

        def finish(res: TrialResult) -> None:
            if res.trial in open_trials:
                open_trials.discard(res.trial)
                on_result(res)

        while open_trials:
            while len(self._pool) < min(n_workers, len(open_trials)):
                self._pool.append(self._start(trial_fn, settings))
            for w in self._pool:
                if not w.batch and queue:
                    w.batch.extend(queue.popleft() for _ in range(min(size, len(queue))))
                    self._send(w, list(w.batch))
            ready = wait([w.conn for w in self._pool] + [w.process.sentinel for w in self._pool], timeout=TICK_S)
            for w in list(self._pool):
                if w.conn in ready or w.process.sentinel in ready:
                    self._drain(w, finish)
                if not w.process.is_alive():
                    self._drain(w, finish)
                    self._lost(w, queue, deaths, finish)
                elif w.started is not None and w.batch:
                    limit = w.batch[0].timeout_s
                    if limit is not None and time.monotonic() - w.started > limit + STOP_GRACE_S + KILL_MARGIN_S:
                        job = w.batch.popleft()
                        log.info("worker %s silent past the timeout of %s: killed", w.process.pid, job.trial.label)
                        self._kill(w)
                        w.started = None
                        finish(TrialResult.crashed(job.trial, timeout_error(limit), worker_pid=w.process.pid or 0))
                        self._lost(w, queue, deaths, finish)
            if on_tick is not None:
                on_tick()
        self._stop_idle()

    # ------------------------------------------------------------------------------------------- workers

    def _start(self, trial_fn: TrialFn, settings: TrialSettings) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        proc = self._ctx.Process(target=_worker_main, args=(child, trial_fn, settings), daemon=True,
                                 name="wsort-bench-worker")
        proc.start()
        child.close()
        return _Worker(proc, parent)

    @staticmethod
    def _send(w: _Worker, batch: list[Job]) -> None:
        with contextlib.suppress(OSError):  # the worker died; its sentinel says so next
            w.conn.send(batch)

    @staticmethod
    def _drain(w: _Worker, finish: Callable[[TrialResult], None]) -> None:
        """Handle every message the worker has sent."""
        try:
            while w.conn.poll():
                kind, payload = w.conn.recv()
                if kind == "start":
                    w.started = time.monotonic()
                elif kind == "result":
                    w.ran_any = True
                    if w.batch and w.batch[0].trial == payload.trial:
                        w.batch.popleft()
                    w.started = None
                    finish(payload)
        except (EOFError, OSError):
            pass

    def _lost(self, w: _Worker, queue: deque[Job], deaths: dict[Trial, int],
              finish: Callable[[TrialResult], None]) -> None:
        """A worker is gone: its running trial is retried (or reported), the rest of its batch re-queued."""
        self._pool.remove(w)
        w.conn.close()
        w.process.join(JOIN_S)
        if w.ran_any or w.started is not None:
            self._failed_starts = 0
        else:
            self._failed_starts += 1
            if self._failed_starts >= WORKER_DEATH_ATTEMPTS:
                raise ExecutorError(f"local pool: {self._failed_starts} worker processes in a row exited before "
                                    f"running a trial (exit code {w.process.exitcode})")
        if w.batch and w.started is not None:  # it died while running this trial
            job = w.batch.popleft()
            deaths[job.trial] = deaths.get(job.trial, 0) + 1
            log.info("worker %s died running %s (exit code %s, %d time%s)", w.process.pid, job.trial.label,
                     w.process.exitcode, deaths[job.trial], "" if deaths[job.trial] == 1 else "s")
            if deaths[job.trial] >= WORKER_DEATH_ATTEMPTS:
                finish(TrialResult.crashed(job.trial, WORKER_DIED))
            else:
                queue.appendleft(job)
        queue.extendleft(reversed(w.batch))

    def _kill(self, w: _Worker) -> None:
        if w.process.is_alive():
            w.process.kill()
        w.process.join(JOIN_S)

    def _stop_idle(self) -> None:
        """Every job is done: let the workers exit."""
        for w in self._pool:
            self._send(w, None)  # type: ignore[arg-type]
        for w in self._pool:
            w.process.join(JOIN_S)
        self.close()

    def close(self) -> None:
        for w in self._pool:
            if w.process.is_alive():
                w.process.terminate()
        for w in self._pool:
            w.process.join(JOIN_S)
            if w.process.is_alive():
                w.process.kill()
                w.process.join(JOIN_S)
            w.conn.close()
        self._pool.clear()


def _worker_main(conn: Connection, trial_fn: TrialFn, settings: TrialSettings) -> None:
    """A worker process: run the batches it is sent, reporting each trial's start and result."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the bench's process handles a Ctrl-C and stops the workers
    for name in _SINGLE_THREAD_ENV:  # one BLAS thread per worker: the workers already fill the cores
        os.environ.setdefault(name, "1")
    try:
        while True:
            batch = conn.recv()
            if batch is None:
                return
            for job in batch:
                conn.send(("start", job.trial))
                result, stuck = attempt(trial_fn, job, settings)
                conn.send(("result", result))
                if stuck:  # a trial's thread would not stop: leave it behind with this process
                    conn.close()
                    os._exit(0)
    except (EOFError, OSError):  # the bench's process is gone
        return
