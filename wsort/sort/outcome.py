"""What the sorting loop is asked to do (its options) and what it reports (its events, picks with each pick's
apparent size and height, pushes and the outcome), as the loop itself sees them: no ground truth (scoring adds
physics' verdict, :mod:`wsort.sim.episode`)."""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from wsort.cell.watchdog import DEFAULT_COMMAND_TIMEOUT_S
from wsort.motion.planner import Move, PlannerOptions
from wsort.vision import Detection

DEFAULT_MAX_PUSHES = 6  # singulation pushes per run at most (then blocked cubes are skipped)
REPLAN_MARGINS = (0.005, 0.003)  # [m] smaller inflations of neighbour cubes tried when no pick path is found
SAME_CUBE_TOL = 0.015  # [m] two detections of one colour closer than this are the same object


class State(enum.Enum):
    CAPTURE = "capture"
    DETECT = "detect"
    CHOOSE = "choose"
    PICK = "pick"
    VERIFY_GRASP = "verify_grasp"
    PLACE = "place"
    VERIFY_PLACE = "verify_place"
    PUSH = "push"
    DONE = "done"


@dataclass(frozen=True)
class SortOptions:
    """Options of the sorting loop.

    Attributes:
        max_attempts: Grasp attempts per cube before it is skipped.
        empty_captures: Consecutive empty captures that end the run.
        empty_wait_s: Simulated wait between empty captures [s].
        max_cycles: Bound on state transitions (a safety net against a loop that never ends).
        planner: Options of the motion planner.
        command_timeout_s: Real time [s] a cell command may take beyond its own duration before the cell is
            taken for hung: it is stopped and the run ends, reported (``None``: wait for ever).
        max_pushes: Singulation pushes per run at most (then blocked cubes are skipped).
        watch_xy: Where the next cube appears in a sequential task (the course's point E) [m], or ``None``.
            After a release the arm looks at it from the viewing pose of least time on its way
            (:mod:`wsort.motion.viewing`) instead of the capture pose, when the calibration can be carried there.
    """

    max_attempts: int = 3
    empty_captures: int = 2
    empty_wait_s: float = 0.2
    max_cycles: int = 400
    planner: PlannerOptions | None = None
    command_timeout_s: float | None = DEFAULT_COMMAND_TIMEOUT_S
    max_pushes: int = DEFAULT_MAX_PUSHES
    watch_xy: tuple[float, float] | None = None


@dataclass
class PushRecord:
    """One singulation push, as the loop saw it.

    Attributes:
        color: The pushed cube's colour.
        xy: Its detected table position before the push [m].
        to_planned: Where the stroke was planned to leave it [m].
        to_measured: Where the next capture saw it [m] (``None`` until then, or when not seen).
        direction_deg: Push direction in the table plane [deg].
        distance_m: Planned travel [m].
        move: The stroke.
    """

    color: str
    xy: tuple[float, float]
    to_planned: tuple[float, float]
    direction_deg: float
    distance_m: float
    to_measured: tuple[float, float] | None = None
    moves: tuple[Move, ...] = ()
    stops: tuple[np.ndarray, ...] = ()  # arm q at the pre-push pose, the stroke's end and the capture pose after it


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
    stops: list[np.ndarray] = field(default_factory=list)  # arm q at every stop (tool actuation, image), from the first motion
    first_motion_t: float | None = None
    last_release_t: float | None = None
    actuations: int = 0
    release_retries: int = 0  # times the tool did not let go at a release and was closed and opened again
    deferrals: int = 0  # picks put behind the others because no path cleared the neighbours then
    deferred: list[tuple[str, tuple[float, float]]] = field(default_factory=list)  # each deferral: colour, table xy [m]
    pushes: list[PushRecord] = field(default_factory=list)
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

    def lower_bound_s(self, vmax: Sequence[float], amax: Sequence[float], actuation_s: float) -> float:
        """Sum over moves between stops (tool actuations, and images taken after the first motion) of the slowest
        joint's bang-bang time at ``vmax`` [rad/s] and ``amax`` [rad/s^2], plus ``actuation_s`` [s] per actuation,
        from the first motion to the last release (0 when nothing was released, as task_time_s)."""
        import itertools

        from wsort.motion.limits import lower_bound

        # over the span of task_time_s: from the first motion to the last release (failed grasps after it,
        # on a cube then skipped, are not part of the task time and not of its bound either)
        stops = self.stops if self.span_stops is None else self.stops[:self.span_stops]
        actuations = self.actuations if self.span_actuations is None else self.span_actuations
        if self.last_release_t is None:
            return 0.0
        v, a = np.asarray(vmax, dtype=float), np.asarray(amax, dtype=float)
        return sum((lower_bound(p, q, v, a) for p, q in itertools.pairwise(stops)), 0.0) + actuations * actuation_s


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


__all__ = ["DEFAULT_COMMAND_TIMEOUT_S", "DEFAULT_MAX_PUSHES", "REPLAN_MARGINS", "SAME_CUBE_TOL", "Event", "PickRecord",
           "PushRecord", "SortOptions", "SortOutcome", "State", "fmt_xy", "same_object", "xy_of"]
