"""What a run reports to its recordings (the Rerun recording, the demo video) besides the cell's traffic.

A :class:`RunObserver` is a :class:`~wsort.cell.observed.CellObserver` (images, motions, tool actions through
the cell interface) that also gets every physics step, every state-machine event with the loop's own account
so far, and the end of the run: :meth:`RunObserver.finish` with the scored result, or :meth:`RunObserver.abort`
when the run was interrupted.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from typing import Any

from wsort.cell.observed import CellObserver
from wsort.cell.results import StepEvent
from wsort.errors import ConfigError, InputError

log = logging.getLogger(__name__)


class RunObserver(CellObserver):
    """Base class: every method does nothing unless overridden; :meth:`on_event` forwards each capture's
    detections to :meth:`on_detections` once (the loop's ``outcome.detections`` holds one list per capture)."""

    kind = ""  # "video", "rerun"
    _detections_seen = 0

    def on_step(self, event: StepEvent) -> None:
        """One physics step."""

    def on_event(self, event: Any, outcome: Any) -> None:
        """A state-machine event (``Event(t, state, message)``) and the loop's ``SortOutcome`` so far."""
        dets = getattr(outcome, "detections", None)
        if dets is not None and len(dets) > self._detections_seen:
            self._detections_seen = len(dets)
            self.on_detections(dets[-1], float(event.t))

    def on_detections(self, detections: Sequence[Any], t: float) -> None:
        """What the loop detected in the latest image (:class:`~wsort.vision.Detection` list), at ``t``."""

    def finish(self, result: Any = None) -> None:
        """The run ended (``result``: its :class:`~wsort.sim.episode.SortResult`, when there is one): write."""

    def fail(self, error: BaseException) -> None:
        """The run raised ``error`` (not an interruption): by default as :meth:`abort`."""
        self.abort()

    def abort(self) -> None:
        """The run was interrupted: write nothing, leave any existing file as it was."""


class RunObservers(list[RunObserver]):
    """A run's observers, as a context manager: an exception inside the ``with`` ends each of them, by
    :meth:`RunObserver.fail` for an error of the run, by :meth:`RunObserver.abort` for an interruption (Ctrl-C)
    or bad input (nothing was run); the exception goes on. After a normal exit, :meth:`finish` writes them."""

    def __enter__(self) -> RunObservers:
        return self

    def __exit__(self, exc_type: Any, exc: BaseException | None, tb: Any) -> None:
        if exc is None:
            return
        for o in self:
            try:
                if isinstance(exc, Exception) and not isinstance(exc, (InputError, ConfigError)):
                    o.fail(exc)
                else:
                    o.abort()
            except Exception:  # never hide the run's own exception
                log.exception("%s observer could not end", o.kind)
                o.abort()

    def finish(self, result: Any, keep: Callable[[RunObserver, Any], bool] | None = None) -> None:
        """Finish each observer with the result (or abort those ``keep(observer, result)`` refuses)."""
        try:
            for o in self:
                if keep is not None and not keep(o, result):
                    o.abort()
                else:
                    o.finish(result)
        except BaseException:
            for o in self:
                o.abort()
            raise


__all__ = ["RunObserver", "RunObservers"]
