"""What the sorting loop did, in its own view: events, picks (with each pick's apparent size and height), moves."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from wsort.motion.planner import Move
from wsort.vision import Detection

SAME_CUBE_TOL = 0.015  # [m] two detections of one colour closer than this are the same object

@dataclass(frozen=True)
class Event:
    """One state-machine step, as logged."""

    t: float  # cell time [s]
    state: str
    message: str


@dataclass
class PickRecord:
    """One pick attempt: what was seen of the object, and what came of it.

    Attributes:
        shape: The detection's shape; ``size_px`` its apparent size (a disc's radius, a cube's edge) [px];
            ``height_m`` its top's height from that size [m] (``None``: not measured); ``place`` where it went.
    """

    color: str
    xy: tuple[float, float]  # detected table position [m]
    yaw_deg: float
    attempt: int
    held: bool
    placed: bool
    pick_move: Move | None = None
    place_move: Move | None = None
    shape: str = "cube"
    size_px: float = 0.0
    height_m: float | None = None
    place: str | None = None


@dataclass
class SortOutcome:
    """What the controller did (its own view; scoring adds what physics says)."""

    events: list[Event] = field(default_factory=list)
    picks: list[PickRecord] = field(default_factory=list)
    moves: list[Move] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    unknown: list[str] = field(default_factory=list)  # objects no rule covers (also in skipped, unless it stopped)
    stops: list[np.ndarray] = field(default_factory=list)  # arm q at every gripper stop, from the first motion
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


def xy_of(d: Detection) -> tuple[float, float]:
    """The table position of a detection (the loop only keeps detections that have one)."""
    if d.table_xy is None:
        raise ValueError(f"{d.color} detection at pixel ({d.u:.1f}, {d.v:.1f}) has no table position")
    return d.table_xy


def same_object(a: Detection, b: Detection) -> bool:
    """The same cube: one colour, within 2 SAME_CUBE_TOL on the table."""
    return a.color == b.color and float(np.linalg.norm(np.subtract(xy_of(a), xy_of(b)))) < 2 * SAME_CUBE_TOL


def fmt_xy(xy: Sequence[float] | None) -> str:
    return "(?)" if xy is None else f"({xy[0]:.3f}, {xy[1]:.3f})"


__all__ = ["Event", "PickRecord", "SortOutcome", "fmt_xy", "same_object", "xy_of"]
