"""The sorting loop's singulation steps: plan a push among blocked cubes, make it, and see where it left the cube.

A part of :class:`~wsort.sort.controller.SortController` (a mixin: the steps use the loop's own records and
cell), kept apart so that the state machine reads as states; which push separates the cubes is
:mod:`wsort.sort.singulate`'s, how the arm moves for it :mod:`wsort.motion.push`'s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from wsort.cell.interface import CellInterface
from wsort.config import Cell
from wsort.motion.planner import MotionPlanner, Move
from wsort.sort.outcome import REPLAN_MARGINS, PushRecord, SortOptions, SortOutcome, State, fmt_xy, xy_of
from wsort.sort.singulate import PushChoice, Singulator
from wsort.vision import Detection


class PushSteps:
    """The push steps of the loop (see the module docstring); the attributes are the controller's."""

    cell: Cell
    iface: CellInterface
    options: SortOptions
    outcome: SortOutcome
    planner: MotionPlanner
    q_capture: np.ndarray | None
    _singulator: Singulator
    _still_there: list[Detection]
    _last_release: tuple[float, float, float] | None
    _deferred: set[tuple[str, int, int]]
    _event: Callable[[State, str], None]
    _run_move: Callable[[Move], None]
    _take_release: Callable[[], tuple[float, float, float] | None]

    def _plan_push(self, blocked: list[Detection]) -> PushChoice | None:
        """A singulation push among the ``blocked`` cubes (:mod:`wsort.sort.singulate`), or ``None``."""
        if len(self.outcome.pushes) >= self.options.max_pushes or self.q_capture is None:
            return None
        everyone = [*blocked, *(d for d in self._still_there if not any(d is b for b in blocked))]
        released = self._last_release
        between = None if released is None else self.planner.released_obstacle(released)
        push = self._singulator.plan(self.iface.arm_q(), self.q_capture, blocked, everyone,
                                     [None, *REPLAN_MARGINS], between)
        if push is None:
            why = "no push separates them" if self._singulator.can_push else f"the {self.cell.tool.kind} tool does not push"
            self._event(State.PUSH, f"{len(blocked)} cubes blocked: {why}")
            return None
        self._take_release()
        m, d = push.moves, push.target
        self.outcome.pushes.append(PushRecord(d.color, xy_of(d), m.cube_to, math.degrees(m.direction), m.distance))
        return push

    def _run_push(self, push: PushChoice) -> None:
        """Push, stop at the stroke's end, go back to the capture pose (the next capture re-detects)."""
        rec, m = self.outcome.pushes[-1], push.moves
        self._event(State.PUSH, f"{rec.color} cube at {fmt_xy(rec.xy)}: push {1000 * rec.distance_m:.0f} mm at "
                    f"{rec.direction_deg:.0f} deg to {fmt_xy(rec.to_planned)} ({push.duration_s:.2f} s; frees "
                    f"{push.frees} of the blocked cubes)")
        stops = []
        for move in (m.approach, m.stroke, push.leave):
            self._run_move(move)
            stops.append(self.iface.arm_q())
        self.outcome.stops.extend(stops)
        rec.moves, rec.stops = (m.approach, m.stroke, push.leave), tuple(stops)
        self._deferred.clear()  # a push changes the neighbourhood of every blocked cube

    def _measure_push(self, dets: Sequence[Detection]) -> None:
        """Where the capture after a push sees the pushed cube: the nearest detection of its colour."""
        if not self.outcome.pushes or self.outcome.pushes[-1].to_measured is not None:
            return
        rec = self.outcome.pushes[-1]
        near = [d for d in dets if d.color == rec.color and d.table_xy is not None]
        if near:
            best = min(near, key=lambda d: float(np.hypot(*np.subtract(xy_of(d), rec.to_planned))))
            rec.to_measured = xy_of(best)
            self._event(State.DETECT, f"the pushed {rec.color} cube is at {fmt_xy(rec.to_measured)} (planned "
                        f"{fmt_xy(rec.to_planned)})")
