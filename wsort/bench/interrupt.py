"""SIGINT and SIGTERM as an exception, so that a bench interrupted either way stops its workers and keeps its journal.

Python turns SIGINT into :class:`KeyboardInterrupt`, but SIGTERM (what ``kill``, a CI runner's timeout or a
cluster's scheduler send) ends the process at once by default: no ``finally`` runs, the worker processes are
orphaned and the temporary folder stays. Inside :func:`interrupts_raise` both raise :class:`BenchInterrupted`
in the main thread; after the first, both are ignored until the block is left, so the clean-up (stopping the
workers, closing the journal, removing temporary files) runs to its end.

The exception can land where Python cannot raise it (a ``__del__`` run by the garbage collector, e.g. a Dask
future's): Python then prints "Exception ignored in ..." and a traceback. Within the block such a swallowed
:class:`BenchInterrupted` is kept silent (``sys.unraisablehook``) and honoured at the block's end or at the next
:func:`raise_if_interrupted`, so an interrupted bench still prints its one line.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class BenchInterrupted(BaseException):  # noqa: N818 - like KeyboardInterrupt, not an error
    """The bench received SIGINT or SIGTERM.

    Attributes:
        signum: The signal's number.
    """

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__(signal.Signals(signum).name)

    @property
    def name(self) -> str:
        """``"SIGINT"`` or ``"SIGTERM"``."""
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        """The shell's convention: 128 + the signal's number (130 for SIGINT, 143 for SIGTERM)."""
        return 128 + self.signum


@contextmanager
def interrupts_raise() -> Iterator[None]:
    """Within the block, SIGINT and SIGTERM raise :class:`BenchInterrupted` (main thread only; elsewhere a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in SIGNALS}
    _pending.clear()

    def handler(signum: int, frame: FrameType | None) -> None:
        for s in SIGNALS:
            signal.signal(s, signal.SIG_IGN)
        _pending.append(signum)
        raise BenchInterrupted(signum)

    previous_hook = sys.unraisablehook

    def unraisable(info: sys.UnraisableHookArgs) -> None:
        if not isinstance(info.exc_value, BenchInterrupted):
            previous_hook(info)

    for s in SIGNALS:
        signal.signal(s, handler)
    sys.unraisablehook = unraisable
    try:
        yield
        # the handler's exception can land where Python swallows it (a __del__ run by the garbage collector, an
        # asyncio callback): the signal is honoured here all the same
        raise_if_interrupted()
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        sys.unraisablehook = previous_hook


_pending: list[int] = []  # signals received inside interrupts_raise, in order


def raise_if_interrupted() -> None:
    """Raise :class:`BenchInterrupted` when a signal arrived inside :func:`interrupts_raise` but its exception
    was swallowed where it was raised (call it where the bench takes stock, e.g. after each result)."""
    if _pending:
        raise BenchInterrupted(_pending[0])
