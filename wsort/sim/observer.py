"""What a run reports to its recordings (the Rerun recording, the demo video) besides the cell's traffic.

A :class:`RunObserver` is a :class:`~wsort.cell.observed.CellObserver` (images, motions, tool actions through
the cell interface) that also gets every physics step, every state-machine event with the loop's own account
so far, and the end of the run: :meth:`RunObserver.finish` with the scored result, or :meth:`RunObserver.abort`
when the run was interrupted.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from wsort.cell.observed import CellObserver
from wsort.cell.results import StepEvent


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


__all__ = ["RunObserver"]
