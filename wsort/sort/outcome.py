"""What the sorting loop did, in its own view: its events, picks and skips (scoring adds what physics says)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wsort.motion.planner import Move
from wsort.vision import Detection


@dataclass(frozen=True)
class Event:
    """One state-machine step, as logged."""

    t: float  # cell time [s]
    state: str
    message: str


@dataclass
class PickRecord:
    color: str
    xy: tuple[float, float]  # detected table position [m]
    yaw_deg: float
    attempt: int
    held: bool
    placed: bool
    pick_move: Move | None = None
    place_move: Move | None = None


@dataclass
class SortOutcome:
    """What the controller did (its own view; scoring adds what physics says)."""

    events: list[Event] = field(default_factory=list)
    picks: list[PickRecord] = field(default_factory=list)
    moves: list[Move] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    unknown: list[str] = field(default_factory=list)  # objects no rule covers (also in skipped, unless it stopped)
    stops: list[np.ndarray] = field(default_factory=list)  # arm q at every stop (tool actuation, image), from the first motion
    first_motion_t: float | None = None
    last_release_t: float | None = None
    actuations: int = 0
    deferrals: int = 0  # picks put behind the others because no path cleared the neighbours then
    planning_s: list[float] = field(default_factory=list)
    detections: list[list[Detection]] = field(default_factory=list)
    # what the loop learnt about each cube, for the per-cube fate (its own view: colour, table xy [m], note)
    skips: list[tuple[str, tuple[float, float], str, tuple[float, float]]] = field(default_factory=list)  # + pixel
    losses: list[tuple[str, tuple[float, float], str]] = field(default_factory=list)
    stopped: str | None = None  # why the run ended early (the cell stopped or timed out), else None
    span_stops: int | None = None  # len(stops) at the last release: the lower bound's span ends there
    span_actuations: int | None = None  # actuations at the last release

    @property
    def task_time_s(self) -> float:
        if self.first_motion_t is None or self.last_release_t is None:
            return 0.0
        return self.last_release_t - self.first_motion_t


__all__ = ["Event", "PickRecord", "SortOutcome"]
