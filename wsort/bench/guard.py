"""A per-trial timeout that works in any thread of any worker (a local process, a Dask worker's task thread).

The trial runs in a helper thread; the caller waits for it at most ``timeout_s``. When the time is up,
:class:`TrialTimeout` is raised *inside* the helper thread (CPython's ``PyThreadState_SetAsyncExc``): it
arrives at the next bytecode the trial executes -- a physics run returns to Python at every 240 Hz step -- so
the trial unwinds through its ``finally`` blocks (the PyBullet client is disconnected) and the worker goes on.
:class:`TrialTimeout` derives from :class:`BaseException`, so the trial's own ``except Exception`` handlers do
not swallow it. A thread stuck inside one C call cannot be reached this way; after :data:`STOP_GRACE_S` it is
left behind (a daemon thread) and reported as ``stuck``: the local pool then replaces that worker process.
"""

from __future__ import annotations

import ctypes
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")

STOP_GRACE_S = 5.0  # [s] how long a timed-out trial may take to unwind (a few physics steps, a disconnect)


class TrialTimeout(BaseException):  # noqa: N818 - raised into a thread like KeyboardInterrupt, not an error
    """Raised inside a trial's thread when its time is up."""


@dataclass(frozen=True)
class Outcome(Generic[T]):
    """How a guarded call ended.

    Attributes:
        value: What the call returned (``None`` if it timed out).
        timed_out: The call ran longer than its timeout.
        stuck: It timed out and did not stop within :data:`STOP_GRACE_S` (its thread is left running).
    """

    value: T | None
    timed_out: bool = False
    stuck: bool = False


def call_with_timeout(fn: Callable[[], T], timeout_s: float | None, grace_s: float = STOP_GRACE_S) -> Outcome[T]:
    """Call ``fn()`` in a helper thread and stop it after ``timeout_s`` [s] (``None``: no limit, called here).

    An exception raised by ``fn`` is raised here.
    """
    if timeout_s is None:
        return Outcome(fn())
    box: dict[str, object] = {}

    def target() -> None:
        try:
            try:
                box["value"] = fn()
            except TrialTimeout:
                box["timed_out"] = True
            except BaseException as exc:  # handed to the caller
                box["error"] = exc
        except TrialTimeout:  # arrived between the statements above: the call is over either way
            pass

    thread = threading.Thread(target=target, name="wsort-trial", daemon=True)
    thread.start()
    thread.join(timeout_s)
    if thread.is_alive():
        _raise_in(thread, TrialTimeout)
        thread.join(grace_s)
        if "value" not in box:
            return Outcome(None, timed_out=True, stuck=thread.is_alive())
    if "error" in box:
        raise box["error"]  # type: ignore[misc]
    if "value" not in box:
        return Outcome(None, timed_out=True)
    return Outcome(box["value"])  # type: ignore[arg-type]


def _raise_in(thread: threading.Thread, exc_type: type[BaseException]) -> None:
    """Raise ``exc_type`` in ``thread`` at its next bytecode (a no-op if it has just ended)."""
    if thread.ident is not None:
        ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread.ident), ctypes.py_object(exc_type))
