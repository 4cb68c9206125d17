"""The cluster executor: the trials as batches of Dask tasks, on a scheduler's workers (``wsort bench --cluster``).

Dask distributed is an optional extra (``pip install 'wsort[cluster]'``), imported only here and only when a
cluster is asked for. The targets:

- an address (``tcp://scheduler:8786``) or a scheduler file, of a cluster started elsewhere with
  ``dask scheduler`` and ``dask worker`` (or dask-jobqueue, dask-kubernetes); its workers need wsort installed
  and nothing else: the trials carry their input files as data (:mod:`wsort.bench.inputs`);
- ``local``: a ``LocalCluster`` of worker processes on this machine, every server bound to 127.0.0.1.

Each batch of jobs is one task (:func:`~wsort.bench.attempt.run_batch`); the settings are scattered to every
worker once. Dask itself runs a task again when the worker running it dies, up to the scheduler's
``distributed.scheduler.allowed-failures`` (default 3) times, then fails it with ``KilledWorker``; such a batch
is split into one task per trial, so the trial that kills its workers is found and reported with
:data:`~wsort.bench.attempt.WORKER_DIED` while the others of its batch run. Tasks are submitted with
``retries=0``: a trial that failed on its own merits comes back as a failed result and is never run again.
"""

from __future__ import annotations

import contextlib
import logging
import queue
import shutil
import signal
import tempfile
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any

from wsort.bench.attempt import WORKER_DIED, Job, run_batch
from wsort.bench.budget import batch_size
from wsort.bench.executor import TICK_S, ExecutorError, TrialExecutor
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings
from wsort.errors import InputError

log = logging.getLogger(__name__)

LOCAL = "local"  # --cluster local: a LocalCluster on this machine
LOOPBACK = "127.0.0.1"  # where a local cluster's scheduler, workers, nannies and HTTP servers listen
CONNECT_TIMEOUT_S = 10.0  # [s] to reach a scheduler
CLOSE_TIMEOUT_S = 10.0  # [s] to close the client and a local cluster
WORKERS_REFRESH_S = 1.0  # [s] the worker count shown in the progress bar is at most this old
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}  # one core per worker
INSTALL_HINT = "pip install 'wsort[cluster]'"


class ClusterError(ExecutorError):
    """The Dask cluster cannot be reached or was lost."""


def dask_setup(worker: Any) -> None:
    """Dask's preload hook, run in each worker process of a local cluster: ignore SIGINT.

    A Ctrl-C goes to the terminal's whole process group; the bench's process handles it and shuts the
    cluster down, so the workers must not die of it first (each printing a ``KeyboardInterrupt`` traceback).
    """
    with contextlib.suppress(ValueError):  # not the main thread: nothing to do
        signal.signal(signal.SIGINT, signal.SIG_IGN)


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError as exc:
        raise InputError(f"--cluster: needs Dask distributed, which is not installed ({INSTALL_HINT}; {exc})") from None
    return distributed


class DaskExecutor(TrialExecutor):
    """Trials on a Dask cluster.

    Args:
        address: ``tcp://host:port`` of a scheduler, or :data:`LOCAL` for a LocalCluster on 127.0.0.1.
        scheduler_file: A scheduler's JSON file (``dask scheduler --scheduler-file``), instead of ``address``.
        local_workers: Worker processes of a local cluster (one thread each).

    Raises:
        InputError: Dask is not installed, or the scheduler cannot be reached (names the option).
    """

    def __init__(self, *, address: str | None = None, scheduler_file: str | None = None,
                 local_workers: int = 2) -> None:
        distributed = _import_distributed()
        self._tmp: str | None = None
        self._cluster: Any = None
        self._target = address if address is not None else f"scheduler file {scheduler_file}"
        self._description = "dask local cluster" if address == LOCAL else f"dask {self._target}"
        self._futures: dict[Any, list[Job]] = {}
        self._workers = (0, -1e9)  # (count, time.monotonic() of the count)
        try:
            if address == LOCAL:
                import dask

                self._tmp = tempfile.mkdtemp(prefix="wsort-dask-")
                with dask.config.set({"temporary-directory": self._tmp}):  # the scheduler's scratch space too
                    self._cluster = distributed.LocalCluster(
                        n_workers=local_workers, threads_per_worker=1, processes=True, host=LOOPBACK,
                        dashboard_address=None, scheduler_kwargs={"dashboard_address": f"{LOOPBACK}:0"},
                        local_directory=self._tmp, silence_logs=logging.CRITICAL, env=dict(WORKER_ENV),
                        preload=[__name__])  # dask_setup below
                self._client = distributed.Client(self._cluster, set_as_default=False)
            elif scheduler_file is not None:
                self._client = distributed.Client(scheduler_file=scheduler_file, timeout=CONNECT_TIMEOUT_S,
                                                  set_as_default=False)
            else:
                self._client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            self.close()
            option = "--scheduler-file" if scheduler_file is not None else "--cluster"
            raise InputError(f"{option}: cannot reach the Dask scheduler at {self._target} "
                             f"({type(exc).__name__}: {' '.join(str(exc).split())})") from None
        except BaseException:
            self.close()
            raise

    @property
    def address(self) -> str:
        """The scheduler's address."""
        return str(self._client.scheduler.address)

    @property
    def client(self) -> Any:
        """The ``distributed.Client`` (for tests and tools)."""
        return self._client

    def describe(self) -> str:
        return self._description

    def workers(self) -> int:
        count, when = self._workers
        if time.monotonic() - when > WORKERS_REFRESH_S:
            try:
                info = self._client.scheduler_info(n_workers=-1)
            except TypeError:  # distributed before the n_workers argument
                info = self._client.scheduler_info()
            except OSError:
                return count
            count = len(info.get("workers", {}))
            self._workers = (count, time.monotonic())
        return count

    def run(self, jobs: Sequence[Job], *, trial_fn: TrialFn, settings: TrialSettings, expected_s: float,
            on_result: Callable[[TrialResult], None], on_tick: Callable[[], None] | None = None) -> None:
        if not jobs:
            return
        done: queue.Queue[Any] = queue.Queue()
        shared = self._client.scatter(settings, broadcast=True, hash=False)
        size = batch_size(len(jobs), max(1, self.workers()), expected_s)
        tag = uuid.uuid4().hex[:8]
        count = 0

        def submit(batch: list[Job]) -> None:
            nonlocal count
            count += 1
            fut = self._client.submit(run_batch, trial_fn, batch, shared, pure=False, retries=0,
                                      key=f"wsort-trials-{tag}-{count}")
            self._futures[fut] = batch
            fut.add_done_callback(done.put)  # called in another thread

        for i in range(0, len(jobs), size):
            submit(list(jobs[i:i + size]))
        while self._futures:
            try:
                fut = done.get(timeout=TICK_S)
            except queue.Empty:
                if on_tick is not None:
                    on_tick()
                continue
            batch = self._futures.pop(fut, None)
            if batch is None:
                continue
            if fut.status == "finished":
                for res in fut.result():
                    on_result(res)
                continue
            exc = fut.exception() if fut.status == "error" else None
            if exc is not None and type(exc).__name__ == "KilledWorker":
                if len(batch) > 1:  # find the trial that kills its workers: each on its own
                    log.info("a batch of %d trials killed its workers: running them one by one", len(batch))
                    for job in batch:
                        submit([job])
                else:
                    on_result(TrialResult.crashed(batch[0].trial, WORKER_DIED))
            elif exc is not None:  # the task itself failed (e.g. a result that cannot be sent back)
                for job in batch:
                    on_result(TrialResult.crashed(job.trial, exc))
            else:
                raise ClusterError(f"--cluster: the Dask scheduler at {self._target} dropped a batch of trials "
                                   f"(status {fut.status}); the finished trials are kept, continue with --resume")
            if on_tick is not None:
                on_tick()

    def close(self) -> None:
        client = getattr(self, "_client", None)
        if client is not None:
            if self._futures:
                try:
                    client.cancel(list(self._futures), force=True)
                except Exception as exc:  # closing anyway
                    log.info("cancelling the batches: %s", exc)
                self._futures.clear()
            client.close(timeout=CLOSE_TIMEOUT_S)
            self._client = None
        if self._cluster is not None:
            self._cluster.close(timeout=CLOSE_TIMEOUT_S)
            self._cluster = None
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None
