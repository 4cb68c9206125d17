"""Singulation: when cubes block each other so that no grasp reaches them, push one apart.

Decided from what the camera saw (detections on the table) and the arm's own model, never from the
simulator's ground truth.

**Crowded.** Two cubes whose footprints (squares of the cube's edge at the detected yaw) are closer than
:data:`CROWDED_GAP` cannot be picked one by one: the carried cube would start its lift inside the other's
margin, and the fingers need more room than that. Such a cube is treated like one no pick path reaches: it
is deferred, and pushed once every cube left is blocked.

**Which push.** For every blocked cube, each of its four face normals ``d`` as push direction (a flat pusher
on a face pushes it straight) whose pushed face has :data:`REAR_DEPTH` of room behind it (no other cube there:
a cube is never pushed from the side a neighbour touches), and each distance of :data:`PUSH_DISTANCES`, the
end pose is kept when

* it lies inside the recognition area, :data:`AREA_MARGIN` from its edges (free space the camera sees);
* the cube's footprint, swept along the push, never comes closer to another cube than
  ``min(its gap at the start, SWEEP_CLEARANCE)`` (less :data:`SWEEP_SLACK`): it slides along a neighbour it
  touches, or moves away, but never into one;
* at the end the cube is not crowded and has a collision-free grasp goal among the others (inflated by
  :data:`GRASP_CHECK_MARGIN`).

Each (cube, direction) keeps its shortest such distance; they are ranked by how many of the blocked cubes
would then have a free grasp goal (most first), then by distance, and planned in turn
(:func:`wsort.motion.push.plan_push`, each of :data:`LATERAL_OFFSETS` along the face) until one plans:
approach, stroke and the move back to the capture pose, all collision-checked and timed. A push once made is
not made again (the same cube, the same direction): if it did not separate the cubes, another is tried, and
when none is left the loop skips the blocked cubes. A tool that does not push (a suction cup,
:func:`wsort.motion.push.pusher_of`) plans none.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.config import Cell
from wsort.errors import PlanningError, UnreachableError
from wsort.motion.collision import CollisionScene, Obstacle
from wsort.motion.planner import MotionPlanner, Move
from wsort.motion.push import PushMoves, plan_push, pushed_obstacle, pusher_of
from wsort.vision import Detection

log = logging.getLogger(__name__)

CROWDED_GAP = 0.004  # [m] footprints closer than this are crowded: a carried cube's lift starts inside the least
# re-planning margin of its neighbour (3 mm less the carried cube's 1 mm shrink), with 2 mm for detection error
PUSH_DISTANCES = (0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.05)  # [m] cube travels tried, shortest first
LATERAL_OFFSETS = (0.0, 0.004, -0.004, 0.008, -0.008)  # [m] pusher offsets along the face tried (clear a neighbour)
AREA_MARGIN = 0.02  # [m] a pushed cube's centre ends at least this far inside the recognition area
SWEEP_CLEARANCE = 0.005  # [m] a pushed cube keeps this gap to every other cube that it did not touch already
SWEEP_SLACK = 0.0005  # [m] numerical slack of that check
SWEEP_STEP = 0.001  # [m] the sweep is checked every this much travel
GRASP_CHECK_MARGIN = 0.005  # [m] inflation of the other cubes when checking that a grasp goal is free at the end
TRIED_RADIUS = 0.005  # [m] a cube detected this close to where a push of its colour started is the same cube
LEAVE_ACCEL_SCALE = 0.9  # share of the acceleration limits the move leaving a pushed cube is planned with: its start
# lifts the finger along the cube's face, and that contact shook the wrist to 1.07x its limit at full acceleration
LEAVE_STRAIGHT = 0.022  # [m] straight vertical lift off a pushed cube: the pusher rests on its face, and a transfer
# that turns while the finger is still beside the face (8 mm of retreat) shook the wrist to 1.17x its limit
REAR_DEPTH = 0.005  # [m] room a pusher needs behind the face it pushes, at least (a finger's pad, a cup's side)
REAR_INSET = 0.002  # [m] that room is checked over the face less this at each side (a neighbour touching the next face
# may reach its corner; the pusher is offset along the face to clear it)
PLANS_PER_PUSH = 8  # (cube, direction) choices planned at most before singulation gives up


@dataclass(frozen=True)
class PushChoice:
    """A planned singulation push and what it is for.

    Attributes:
        target: The cube to push (as detected).
        moves: The approach and the stroke.
        leave: The move from the stroke's end back to the capture pose.
        frees: How many of the blocked cubes have a free grasp goal once the cube is where the push leaves it.
    """

    target: Detection
    moves: PushMoves
    leave: Move
    frees: int

    @property
    def duration_s(self) -> float:
        return self.moves.duration_s + self.leave.duration_s


def footprint(xy: Sequence[float], yaw: float, edge: float) -> np.ndarray:
    """The corners (4, 2) [m] of a cube's footprint: a square of ``edge`` at ``xy`` turned by ``yaw`` [rad]."""
    c, s = math.cos(yaw), math.sin(yaw)
    h = edge / 2
    local = np.array([[h, h], [-h, h], [-h, -h], [h, -h]])
    return np.asarray(xy, dtype=float) + local @ np.array([[c, s], [-s, c]])


def gap(a: np.ndarray, b: np.ndarray) -> float:
    """The distance [m] between two convex polygons (corners (k, 2), in order); negative when they overlap
    (minus the least separating-axis overlap)."""
    overlap = math.inf
    for poly in (a, b):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([-e[1], e[0]]) / max(float(np.hypot(*e)), 1e-12)
            pa, pb = a @ n, b @ n
            sep = max(pb.min() - pa.max(), pa.min() - pb.max())
            if sep > 0:
                return _separated(a, b)
            overlap = min(overlap, -sep)
    return -overlap


def _separated(a: np.ndarray, b: np.ndarray) -> float:
    """Distance between two disjoint convex polygons: the least vertex-to-edge distance either way."""
    best = math.inf
    for p, q in ((a, b), (b, a)):
        for i in range(len(q)):
            u, v = q[i], q[(i + 1) % len(q)]
            d = v - u
            t = np.clip((p - u) @ d / max(float(d @ d), 1e-12), 0.0, 1.0)
            best = min(best, float(np.min(np.linalg.norm(p - (u + t[:, None] * d), axis=1))))
    return best


class Singulator:
    """Finds crowded cubes and plans the push that separates them, for one cell.

    Args:
        cell: The cell (cube edge, recognition area).
        planner: Returns the loop's current planner (it may change, e.g. to slower limits).
        obstacles: The loop's obstacle model: ``obstacles(others, margin)`` for the cubes ``others`` (as
            detected) inflated by ``margin`` [m] (``None``: the planner's), with the table, the pads and the
            cubes already placed.
    """

    def __init__(self, cell: Cell, planner: Callable[[], MotionPlanner],
                 obstacles: Callable[[Sequence[Detection], float | None], list[Obstacle]]) -> None:
        self.cell = cell
        self.planner = planner
        self.obstacles = obstacles
        self.edge = cell.cube.edge
        self._tried: list[tuple[str, tuple[float, float], float]] = []  # pushes planned: colour, table xy, direction
        self._gentle: tuple[MotionPlanner, MotionPlanner] | None = None  # (the loop's planner, its gentler copy)

    def _leave_planner(self, planner: MotionPlanner) -> MotionPlanner:
        """The loop's planner at :data:`LEAVE_ACCEL_SCALE` of its acceleration limits, lifting
        :data:`LEAVE_STRAIGHT` straight up first (made once per planner)."""
        if self._gentle is None or self._gentle[0] is not planner:
            o = planner.options
            self._gentle = (planner, MotionPlanner(planner.cell, dataclasses.replace(
                o, acceleration_scale=o.acceleration_scale * LEAVE_ACCEL_SCALE,
                retreat_straight=max(o.retreat_straight, LEAVE_STRAIGHT))))
        return self._gentle[1]

    @property
    def can_push(self) -> bool:
        """Whether the tool pushes at all (:func:`wsort.motion.push.pusher_of`)."""
        return pusher_of(self.planner()) is not None

    def _was_tried(self, d: Detection, phi: float) -> bool:
        """The same push (a cube of this colour within :data:`TRIED_RADIUS`, the same direction) was made before:
        it did not separate the cubes then, and is not made again."""
        assert d.table_xy is not None
        return any(c == d.color and math.dist(xy, d.table_xy) < TRIED_RADIUS and abs(_wrap(p - phi)) < 0.2
                   for c, xy, p in self._tried)

    def _print(self, d: Detection) -> np.ndarray:
        assert d.table_xy is not None
        return footprint(d.table_xy, math.radians(d.yaw_deg), self.edge)

    def crowding(self, d: Detection, others: Sequence[Detection]) -> Detection | None:
        """The cube of ``others`` whose footprint is nearest ``d``'s, when closer than :data:`CROWDED_GAP`."""
        near = [(gap(self._print(d), self._print(o)), i) for i, o in enumerate(others)
                if o is not d and o.table_xy is not None]
        if not near:
            return None
        g, i = min(near)
        return others[i] if g < CROWDED_GAP else None

    def check_room(self, d: Detection, others: Sequence[Detection]) -> None:
        """Raise :class:`PlanningError` when ``d`` is crowded (no pick can lift it clear of its neighbour)."""
        o = self.crowding(d, others)
        if o is not None:
            g = gap(self._print(d), self._print(o))
            raise PlanningError(f"it touches the {o.color} cube at ({o.table_xy[0]:.3f}, {o.table_xy[1]:.3f}) "  # type: ignore[index]
                                f"(gap {1000 * g:.1f} mm < {1000 * CROWDED_GAP:.0f} mm)")

    def graspable(self, q: np.ndarray, d: Detection, others: Sequence[Detection]) -> bool:
        """``d`` is not crowded and some grasp goal of it is collision-free among ``others``."""
        if self.crowding(d, others) is not None:
            return False
        planner = self.planner()
        assert d.table_xy is not None
        x, y = d.table_xy
        yaw = math.radians(d.yaw_deg)
        try:
            goals = planner.grasp_goals(q, x, y, None, yaw)
        except UnreachableError:
            return False
        target = planner.target_obstacle(x, y, yaw)
        scene = CollisionScene(planner.arm, self.obstacles([o for o in others if o is not d], GRASP_CHECK_MARGIN),
                               None, target)
        return any(not scene.in_collision(g) for g in goals)

    def _sweep_ok(self, d: Detection, others: Sequence[Detection], direction: float, distance: float) -> bool:
        assert d.table_xy is not None
        yaw = math.radians(d.yaw_deg)
        u = np.array([math.cos(direction), math.sin(direction)])
        polys = [self._print(o) for o in others if o is not d and o.table_xy is not None]
        start = self._print(d)
        floors = [min(gap(start, p), SWEEP_CLEARANCE) - SWEEP_SLACK for p in polys]
        for s in np.arange(SWEEP_STEP, distance + 1e-9, SWEEP_STEP):
            moved = footprint(np.asarray(d.table_xy) + s * u, yaw, self.edge)
            if any(gap(moved, p) < f for p, f in zip(polys, floors, strict=True)):
                return False
        return True

    def _rear_free(self, d: Detection, others: Sequence[Detection], direction: float) -> bool:
        """Nothing lies within :data:`REAR_DEPTH` behind the face the pusher would push (opposite ``direction``)."""
        assert d.table_xy is not None
        u = np.array([math.cos(direction), math.sin(direction)])
        n = np.array([-u[1], u[0]])
        c = np.asarray(d.table_xy) - u * (self.edge / 2 + REAR_DEPTH / 2)
        h, w = REAR_DEPTH / 2, self.edge / 2 - REAR_INSET
        strip = np.array([c + u * h + n * w, c - u * h + n * w, c - u * h - n * w, c + u * h - n * w])
        return all(gap(strip, self._print(o)) > 0 for o in others if o is not d and o.table_xy is not None)

    def _candidates(self, q: np.ndarray, blocked: Sequence[Detection], everyone: Sequence[Detection]
                    ) -> list[tuple[int, float, Detection, float]]:
        """(cubes freed, distance [m], cube, direction [rad]) of every admissible push, best first."""
        area = self.cell.recognition_area
        out = []
        for d in blocked:
            assert d.table_xy is not None
            yaw = math.radians(d.yaw_deg)
            for k in range(4):
                phi = _wrap(yaw + k * math.pi / 2)
                if self._was_tried(d, phi) or not self._rear_free(d, everyone, phi):
                    continue
                u = np.array([math.cos(phi), math.sin(phi)])
                for s in PUSH_DISTANCES:
                    xy = np.asarray(d.table_xy) + s * u
                    if not area.contains(float(xy[0]), float(xy[1]), AREA_MARGIN):
                        break  # farther only leaves the area more
                    if not self._sweep_ok(d, everyone, phi, s):
                        break  # farther sweeps the same way
                    moved = dataclasses.replace(d, table_xy=(float(xy[0]), float(xy[1])))
                    after = [moved if o is d else o for o in everyone]
                    if not self.graspable(q, moved, after):
                        continue
                    frees = sum(self.graspable(q, moved if b is d else b, after) for b in blocked)
                    out.append((frees, s, d, phi))
                    break
        out.sort(key=lambda c: (-c[0], c[1]))
        return out

    def plan(self, q: np.ndarray, q_view: np.ndarray, blocked: Sequence[Detection],
             everyone: Sequence[Detection], margins: Sequence[float | None],
             between: Obstacle | None = None) -> PushChoice | None:
        """The push that best separates the ``blocked`` cubes, planned from ``q`` and back to ``q_view`` (the
        capture configuration), or ``None`` when none plans.

        Args:
            everyone: Every cube on the table (the blocked ones included), as detected.
            margins: Inflations [m] of the other cubes tried in turn while planning the moves.
            between: An object between the open fingers at ``q`` (the cube just released), or ``None``.
        """
        planner = self.planner()
        if not self.can_push:
            return None
        for frees, s, d, phi in self._candidates(q, blocked, everyone)[:PLANS_PER_PUSH]:
            assert d.table_xy is not None
            others = [o for o in everyone if o is not d]
            yaw = math.radians(d.yaw_deg)
            for m in margins:
                obstacles = self.obstacles(others, m)
                for lateral in LATERAL_OFFSETS:
                    try:
                        moves = plan_push(planner, q, d.table_xy, yaw, phi, s, obstacles, obstacles, lateral, between)
                        leave = self._leave_planner(planner).plan_to(moves.stroke.trajectory.end, q_view, obstacles, name="push: to capture",
                                                between=pushed_obstacle(planner, moves.cube_to, yaw))
                    except (PlanningError, UnreachableError) as exc:
                        log.debug("push of %s at %.0f deg, %.0f mm, offset %.0f mm: %s", d.color, math.degrees(phi),
                                  1000 * s, 1000 * lateral, exc)
                        continue
                    self._tried.append((d.color, d.table_xy, phi))
                    return PushChoice(d, moves, leave, frees)
        return None


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


__all__ = ["CROWDED_GAP", "PUSH_DISTANCES", "PushChoice", "Singulator", "footprint", "gap"]
