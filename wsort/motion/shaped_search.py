"""The shaped route search: the collision-free shaped path of least design time to one of the candidates.

A part of :class:`~wsort.motion.planner.MotionPlanner` (its third layer, over
:class:`~wsort.motion.polyline_routes.PolylineRoutes`). The search is best-first over (candidate,
:class:`Route`): candidates are shaped (:mod:`wsort.motion.shaping`) in order of lower bound while they
could still beat the best design time found, and checked for collisions in order of design time. A path
that collides is re-shaped where the contact was: a longer straight part at that end
(``STRAIGHT_HEIGHTS``), the via state moved toward it, or a higher transfer (``TRANSFER_HEIGHTS``). Only
the winner is timed by TOPP-RA. The winner's route is also shaped with its straight parts leaning toward the
other end of the move (a cone from the stop in which the waist already turns; a descent onto an object to grasp
only along the fingers' faces), in each of the planner's leaning variants; the fastest free leaning design is
kept when it is faster than the vertical one.
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.errors import PlanningError, UnreachableError
from wsort.motion import constants as K
from wsort.motion.collision import CollisionScene
from wsort.motion.limits import check_limits
from wsort.motion.moves import GoalCandidate, PathPlan, Timing, wrap_angle
from wsort.motion.polyline_routes import PolylineRoutes
from wsort.motion.shaping import Segment, ShapedPath, VerticalPart, ruckig_segment, vertical_part
from wsort.motion.timing import time_geometric_path
from wsort.motion.trajectory import Trajectory

logger = logging.getLogger("wsort.motion.planner")


@dataclass(frozen=True)
class Lean:
    """How far a move's straight parts lean toward the other end of the move [m per m of height] (0: vertical),
    at its start and at its goal, and whether only along the fingers' faces (the share of that direction square
    to the tool's closing axis: open fingers then slide past the faces of the object between them)."""

    start: float = 0.0
    goal: float = 0.0
    start_along_faces: bool = False
    goal_along_faces: bool = False

    def __bool__(self) -> bool:
        return self.start > 0 or self.goal > 0

    @property
    def name(self) -> str:
        def one(v: float, faces: bool) -> str:
            return f"{v:.2f}{' along the faces' if faces and v else ''}"
        return f"leaning {one(self.start, self.start_along_faces)} / {one(self.goal, self.goal_along_faces)}"


@dataclass(frozen=True)
class Route:
    """How a shaped move gets past obstacles: its straight vertical parts [m] (``None``: that end is not a
    stop near the table), the least tool height [m] of its transfer's via state and where in the transfer
    (fraction of its time) that via state is, and how far its straight parts at the start and at the end lean
    toward the other end of the move [m per m of height] (0: vertical)."""

    start: float | None
    end: float | None
    transfer_z: float
    via_at: float = K.VIA_AT
    changes: int = 0
    lean: Lean = Lean()

    @property
    def name(self) -> str:
        leaning = f", {self.lean.name}" if self.lean else ""
        if self.changes == 0:
            return "direct" + leaning
        parts = [f"{k} {h * 1e3:.0f} mm" for k, h in (("start", self.start), ("end", self.end)) if h is not None]
        return f"straight {', '.join(parts)}, over {self.transfer_z:.2f} m at {self.via_at:.2f}{leaning}"

    def successors(self, where: str, transfer_heights: Sequence[float]) -> list[Route]:
        """The routes to try after a contact ``where`` ("start", "end", "middle") on this one: near an end,
        a longer straight part there, or the via state moved toward that end (the transfer stays high for
        longer); in the middle, a higher transfer. Empty when no change is left."""
        if self.changes >= K.ROUTE_CHANGES:
            return []
        out = []
        h = self.start if where == "start" else self.end if where == "end" else None
        if h is not None:
            longer = [x for x in K.STRAIGHT_HEIGHTS if x > h + 1e-9]
            if longer:
                out.append(dataclasses.replace(self, changes=self.changes + 1, start=longer[0]) if where == "start"
                           else dataclasses.replace(self, changes=self.changes + 1, end=longer[0]))
        if where in ("start", "end"):
            step = -K.VIA_SHIFT if where == "start" else K.VIA_SHIFT
            at = round(self.via_at + step, 6)
            if K.VIA_RANGE[0] - 1e-9 <= at <= K.VIA_RANGE[1] + 1e-9:
                out.append(dataclasses.replace(self, via_at=at, changes=self.changes + 1))
        if not out:
            higher = [x for x in transfer_heights if x > self.transfer_z + 1e-9]
            if higher:
                out.append(dataclasses.replace(self, transfer_z=higher[0], changes=self.changes + 1))
        return out


@dataclass(frozen=True)
class Transfer:
    """A shaped path before its transfer is raised (:meth:`ShapedSearch._transfer`): its straight parts (``None``:
    none at that end), the time-optimal ruckig profile between their tops, and the states there (position [rad],
    velocity [rad/s], acceleration [rad/s^2]) at the start's top and at the goal's top.

    Its duration bounds the shaped path's from below: raising the transfer through a via state only adds a
    constraint to a time-optimal profile between the same states."""

    start: VerticalPart | None
    end: VerticalPart | None
    segment: Segment
    top_start: tuple[np.ndarray, np.ndarray, np.ndarray]
    top_end: tuple[np.ndarray, np.ndarray, np.ndarray]

    @property
    def duration(self) -> float:
        """[s] the straight parts' and the unraised profile's design times."""
        return ((self.start.duration if self.start is not None else 0.0) + self.segment.duration
                + (self.end.duration if self.end is not None else 0.0))


class ShapedSearch(PolylineRoutes):
    """The shaped route search (see the module docstring)."""

    def _best_shaped(self, q_start: np.ndarray, cands: list[GoalCandidate], scene: CollisionScene,
                     straight_start: float | None, straight_end: float | None, contacts: list[str],
                     skipped: list[str], group_wrists: bool = False,
                     leans: Sequence[Lean] = ()) -> tuple[GoalCandidate, PathPlan] | None:
        """Best-first search over (candidate, route): the collision-free shaped path of least design time.

        Every candidate starts on the direct route (the default straight parts, the transfer at least
        ``clear_height`` high in its middle; carrying a cube, ``carry_clear_height``, a first route whose one
        successor is the same route at ``clear_height``). When its path collides, the route is changed where the contact
        was: near the start (the first ``ROUTE_END_SHARE`` of the path) the start's straight part gets longer,
        near the goal the goal's, in between the transfer goes higher (``STRAIGHT_HEIGHTS``,
        ``transfer_heights``); a candidate that has run out of changes is dropped. A (candidate, route) is
        shaped (IK of its vertical parts, ruckig) only while the candidate's lower bound is below the least
        design time shaped but not yet checked (it could not be faster otherwise); shaped ones are
        collision-checked in order of design time. So no candidate is given up for a slower one, yet
        usually one or two are shaped and only the winner is timed by TOPP-RA. Before a candidate is raised
        through its via state (an IK solve and two more profiles), its unraised transfer (:meth:`_transfer`), a
        tighter lower bound, is compared with the least design time shaped: when it cannot beat it, the candidate
        is set aside with that bound as its key (and its wrist-turn siblings wait for its turn as they would for
        its shape), the same search with fewer shapes.

        Shortcuts: a contact inside the start's own vertical part rules out that start height for every
        candidate; with ``group_wrists`` (a place), the wrist turns of one slot and branch are a family that
        shares one shape's verdict per route; a changed route is first probed where its parent collided; a
        goal not checked yet is checked only when it is about to be shaped (a colliding goal is never shaped,
        and the entries it leaves in the queue until then change no other candidate's turn); a grasp's goal,
        checked with its path (the walk starts there), drops its candidate when it collides: every route ends
        there, so changing the route cannot help (before, such a candidate's route changes could use up the
        check budget).
        The search gives up after ``SHAPED_CHECKS`` collision checks (a place's low first routes not counted: at
        most one each) or ``SHAPED_SHAPES`` shapes.
        ``leans``: the leaning variants of the winner's route also tried (:class:`Lean`, :meth:`_leaning`,
        :meth:`_lean`).
        A candidate's ``after`` (a lower bound of the move after this one, from its goal) is added to its lower
        bound and to its design time alike: the search then finds the least design time plus ``after``, the goal
        that is best for this move and the next together, with the same guarantee.
        """
        starts: dict[tuple[float, ...], VerticalPart] = {}  # the start's part per height and lean, shared by candidates
        seq = itertools.count()
        leans = _effective(leans, straight_start is not None, straight_end is not None)
        first = Route(straight_start, straight_end,
                      self.options.clear_height if scene.carried is None else self.options.carry_clear_height)
        # (lower bound of this move and the next, tie, cand, route); ``after`` is 0 unless a next move is given
        waiting = [(c.lb + c.after, next(seq), i, first) for i, c in enumerate(cands)]
        heapq.heapify(waiting)
        seen: set[tuple[int, Route]] = set()
        shaped: list[tuple[float, float, int, int, Route, ShapedPath]] = []  # (time, wrist turn, tie, cand, ..)
        # a place's wrist turns of one slot and branch are one family (see the rules below); a grasp's yaws are
        # not: their wrist turns decide the move's time and where the fingers go beside the cube
        families = ([tuple(row) for row in np.round(np.array([c.q_goal for c in cands])[:, self._not_yj], 6).tolist()]
                    if group_wrists and cands else [(float(i),) for i in range(len(cands))])
        collided: dict[tuple[tuple[float, ...], Route], tuple[float, float]] = {}  # family -> (where, design time)
        pending: dict[tuple[tuple[float, ...], Route], float] = {}  # design time of a family's first shape
        # a family whose first member to be shaped was set aside by its bound: that member and its key
        bounded: dict[tuple[tuple[float, ...], Route], tuple[int, float]] = {}
        hints: dict[tuple[int, Route], float] = {}  # where (fraction of the path) the route it changes collided
        # the unraised transfer of a candidate's straight parts (what it depends on of a route: the via state's
        # height and place do not change it), and the (candidate, route) pairs set aside by it
        transfers: dict[tuple[int, float | None, float | None, Lean], Transfer] = {}
        set_aside: set[tuple[int, Route]] = set()
        checks = shapes = 0
        bad_starts: set[tuple[float | None, float, bool]] = set()  # (start height, its lean) whose own start part collides (for every goal)
        while (waiting or shaped) and checks < K.SHAPED_CHECKS and shapes < K.SHAPED_SHAPES:
            if waiting and (not shaped or waiting[0][0] < shaped[0][0]):
                key, _t, i, route = heapq.heappop(waiting)
                if _start_key(route) in bad_starts:
                    continue
                family = (families[i], route)
                if family in collided:  # a sibling collided on this route: go on to its changed routes
                    where, dur = collided[family]
                    self._push_successors(i, route, where, max(dur + cands[i].after, key), waiting, seen, seq, hints)
                    continue
                if family in bounded and bounded[family][0] != i:  # the family's first member is set aside: its
                    # siblings wait for its turn, as they would for its shape (below); once its turn has come
                    # (it was shaped, or dropped), they go on
                    if key < bounded[family][1]:
                        heapq.heappush(waiting, (bounded[family][1], next(seq), i, route))
                        continue
                    del bounded[family]
                if family in pending and pending[family] + cands[i].after > key:  # a sibling is shaped and not
                    # yet checked: its time is this one's too when the wrist does not limit the move, so wait for
                    # its verdict
                    heapq.heappush(waiting, (pending[family] + cands[i].after, next(seq), i, route))
                    continue
                if not self._goal_free(cands[i], scene):  # (checked only now: see the docstring)
                    continue
                try:
                    t_key = (i, route.start, route.end, route.lean)
                    transfer = transfers.get(t_key)
                    if transfer is None:
                        transfer = transfers[t_key] = self._transfer(q_start, cands[i], route, starts)
                    if (i, route) not in set_aside:
                        bound = round(transfer.duration + cands[i].after, 6)
                        if shaped and bound > shaped[0][0] and bound > key:  # it cannot beat the best shaped one
                            set_aside.add((i, route))
                            heapq.heappush(waiting, (bound, next(seq), i, route))  # (yet: see the docstring)
                            if family not in pending and family not in bounded:  # its siblings wait for its turn
                                bounded[family] = (i, bound)
                            continue
                    shapes += 1
                    path = self._shape(q_start, cands[i], route, starts, transfer)
                except (PlanningError, UnreachableError) as exc:
                    skipped.append(f"{route.name}: {exc}")
                    continue
                bounded.pop(family, None)
                pending.setdefault(family, round(path.duration, 6))
                # equal times (a wrist turn that does not limit the move): the least turn, not rounding noise
                heapq.heappush(shaped, (round(path.duration + cands[i].after, 6), _wrist_turn(cands[i], q_start, self._yj),
                                        next(seq), i, route, path))
                continue
            _dur, _sq, _t, i, route, path = heapq.heappop(shaped)
            if _start_key(route) in bad_starts or cands[i].free is False:
                continue
            family = (families[i], route)
            if family in collided:  # a sibling (same slot and branch, another wrist turn) collided on this route:
                where, dur = collided[family]  # it very likely does too; go on to its changed routes
                self._push_successors(i, route, where, max(dur, path.duration) + cands[i].after, waiting, seen, seq, hints)
                continue
            checks += not self._low_first(route)  # (a low first route is one extra check, not the budget's)
            h = hints.get((i, route))
            probe = [] if h is None else [path.length * (h + d) for d in K.HINT_OFFSETS]
            check = scene.check_path(path, path.length, hints=probe)
            if not check.free:
                contacts.append(f"{route.name}: {check.contact}")
                if self._goal_collided(cands[i], check, path.length):  # no route change can help: dropped
                    continue
                if path.start is not None and check.s <= path.start.duration:
                    bad_starts.add(_start_key(route))  # the start's part is the same for every candidate
                collided[family] = (check.s / path.length, path.duration)
                if self._low_first(route) and self._unraised(path, route.via_at):  # the route at clear_height is
                    # this very path: it collides where this one does, so the search goes on from its successors
                    route = dataclasses.replace(route, transfer_z=self.options.clear_height)
                    seen.add((i, route))
                    collided[(families[i], route)] = collided[family]
                self._push_successors(i, route, check.s / path.length, path.duration + cands[i].after, waiting, seen,
                                      seq, hints)
                continue
            try:
                self._check_vertical_shaped(path)
            except PlanningError as exc:
                skipped.append(f"{route.name}: {exc}")
                continue
            if leans:  # the winner's route, its straight parts leaning: kept when its design is faster and free
                route, path = self._leaning(q_start, cands[i], route, path, leans, scene, starts)
            timed = self._timed(path, route.name, skipped)
            if timed is None:
                continue
            return cands[i], PathPlan(path.key_configurations(), (), path, timed[0], route.name, timed[1])
        return None

    def _timed(self, path: ShapedPath, name: str, skipped: list[str]) -> tuple[Trajectory, Timing] | None:
        """The faster of two timings of a shaped path: TOPP-RA's, and the design's own, stretched to keep
        TOPP-RA's acceleration headroom (``DESIGN_TIMING_STRETCH``) and checked like TOPP-RA's. TOPP-RA usually
        matches the design; where a sharp bend makes its samples between gridpoints exceed the limits, its
        retry scales the limits down (by half, at the bend of a leaning straight part) and the design is the
        faster. TOPP-RA's timing is kept unless the design is faster by more than ``DESIGN_TIMING_SLACK``
        (a design at its limits' headroom tracks a little less closely in physics: joint-log accelerations up
        to 4 % over the limit on the iiwa, where TOPP-RA's reached 1 %). ``None`` (the reason in ``skipped``):
        neither is within the limits."""
        try:
            traj = time_geometric_path(path, self.vmax, self._amax_plan, self.rate_hz)
        except PlanningError as exc:  # the design is a timing too: use it, checked like TOPP-RA's
            logger.debug("TOPP-RA failed on a shaped path (%s); timed by its design", exc)
            traj = None
        stretched = path.duration * K.DESIGN_TIMING_STRETCH  # the design's time as a timing
        if traj is not None and traj.duration <= stretched * (1.0 + K.DESIGN_TIMING_SLACK):
            return traj, "toppra"
        design = path.design_trajectory(self.rate_hz, K.DESIGN_TIMING_STRETCH)
        report = check_limits(design, self.vmax, self._amax_plan)
        if report.ok:
            return design, "design"
        if traj is not None:
            return traj, "toppra"
        skipped.append(f"{name}: design timing off the limits ({report})")
        return None

    def _leaning(self, q_start: np.ndarray, cand: GoalCandidate, route: Route, path: ShapedPath,
                 leans: Sequence[Lean], scene: CollisionScene,
                 starts: dict[tuple[float, ...], VerticalPart]) -> tuple[Route, ShapedPath]:
        """The winning ``route`` and ``path``, or the fastest of its variants whose straight parts lean by one
        of ``leans`` toward the other end, when that design is faster, collision-free and straight (one more
        shape per variant; checked in order of design time, until one is free)."""
        variants: list[tuple[float, int, Route, ShapedPath]] = []
        for lean in leans:
            leaning = dataclasses.replace(route, lean=lean)
            try:
                transfer = self._transfer(q_start, cand, leaning, starts)
                if transfer.duration >= path.duration - 1e-6:  # (a lower bound of its design: not faster)
                    continue
                other = self._shape(q_start, cand, leaning, starts, transfer)
            except (PlanningError, UnreachableError):
                continue
            if other.duration < path.duration - 1e-6:
                variants.append((other.duration, len(variants), leaning, other))
        for _dur, _i, leaning, other in sorted(variants, key=lambda v: v[:2]):
            if not scene.check_path(other, other.length).free:
                continue
            try:
                self._check_vertical_shaped(other)
            except PlanningError:
                continue
            return leaning, other
        return route, path

    def _push_successors(self, i: int, route: Route, where: float, duration: float,
                         waiting: list[tuple[float, int, int, Route]], seen: set[tuple[int, Route]],
                         seq: itertools.count, hints: dict[tuple[int, Route], float]) -> None:
        """Queue candidate ``i`` on the routes that change ``route`` where it collided (``where``: fraction of
        the path), each with that fraction as a hint to probe first (a changed route often collides where
        the one it changes did). A changed route is rarely faster than the one it changes, so it is ranked
        by that one's ``duration``."""
        part = "start" if where < K.ROUTE_END_SHARE else "end" if where > 1 - K.ROUTE_END_SHARE else "middle"
        if self._low_first(route):  # a place's first route, lower than clear_height: its one successor is the
            # same route at clear_height, where the search goes on as from a pick's first route
            successors = [dataclasses.replace(route, transfer_z=self.options.clear_height)]
        else:
            successors = route.successors(part, self.options.transfer_heights)
        for nxt in successors:
            hints.setdefault((i, nxt), where)
            if (i, nxt) not in seen:
                seen.add((i, nxt))
                heapq.heappush(waiting, (duration, next(seq), i, nxt))

    def _low_first(self, route: Route) -> bool:
        """``route`` is a first route below ``clear_height`` (a place's, at ``carry_clear_height``)."""
        return route.changes == 0 and route.transfer_z < self.options.clear_height - 1e-9

    def _unraised(self, path: ShapedPath, via_at: float) -> bool:
        """``path``'s transfer (one segment, not raised) has its tool at ``clear_height`` or higher at ``via_at``
        of its time: shaped on the route at ``clear_height``, it would be the same path (:meth:`_shape`)."""
        if len(path.segments) != 1:
            return False
        seg = path.segments[0]
        q_via, _qd = seg.state_at(seg.duration * via_at)
        return bool(self.kin.T_tool_to_base(q_via)[2, 3] >= self.options.clear_height)

    def _transfer(self, q_start: np.ndarray, cand: GoalCandidate, route: Route,
                  starts: dict[tuple[float, ...], VerticalPart]) -> Transfer:
        """The parts of the shaped path from ``q_start`` to ``cand`` on ``route`` before its transfer is raised:
        the straight parts (leaning by ``route.lean`` toward the other end) and the ruckig profile between their
        tops (see :meth:`_shape`)."""
        start = end = None
        if route.start is not None:
            hs = round(route.start, 6)
            ls = self._lean(q_start, cand.q_goal, route.lean.start, route.lean.start_along_faces)
            key = (hs, *ls)
            if key not in starts:
                starts[key] = self._vertical(q_start, hs, ls)
            start = starts[key]
        if route.end is not None:
            le = self._lean(cand.q_goal, q_start, route.lean.goal, route.lean.goal_along_faces)
            end = self._vertical(cand.q_goal, round(route.end, 6), le)
        zero = np.zeros_like(q_start)
        p0, v0, a0 = (start.q_top, start.qd_top, start.qdd_top) if start is not None else (q_start, zero, zero)
        p1, v1, a1 = (end.q_top, -end.qd_top, end.qdd_top) if end is not None else (cand.q_goal, zero, zero)
        seg = ruckig_segment(p0, v0, p1, v1, self.vmax, self._amax_plan, self._jerk_plan, a0, a1)
        return Transfer(start, end, seg, (p0, v0, a0), (p1, v1, a1))

    def _shape(self, q_start: np.ndarray, cand: GoalCandidate, route: Route,
               starts: dict[tuple[float, ...], VerticalPart], transfer: Transfer | None = None) -> ShapedPath:
        """The shaped path (see :mod:`wsort.motion.shaping`) from ``q_start`` to ``cand`` on ``route``: its
        straight parts (leaning by ``route.lean`` toward the other end), a ruckig transfer between their tops,
        raised through a via state (at the route's fraction of the transfer's time) where the tool would be
        lower than the route's transfer height. ``transfer``: its :meth:`_transfer`, when already made."""
        t = transfer if transfer is not None else self._transfer(q_start, cand, route, starts)
        start, end, seg = t.start, t.end, t.segment
        (p0, v0, a0), (p1, v1, a1) = t.top_start, t.top_end
        via_z = route.transfer_z
        jerk = self._jerk_plan
        q_via, qd_via = seg.state_at(seg.duration * route.via_at)
        T = self.kin.T_tool_to_base(q_via)
        if T[2, 3] >= via_z:
            return ShapedPath([seg], start, end)
        T[2, 3] = via_z  # the same state, with the tool raised (the joints keep their velocities there)
        sol = self.kin.solve(T, q_via)
        if sol is None:
            raise PlanningError(f"no IK for the transfer's via point at {via_z:.3f} m")
        return ShapedPath([ruckig_segment(p0, v0, sol.q, qd_via, self.vmax, self._amax_plan, jerk, a0, None),
                           ruckig_segment(sol.q, qd_via, p1, v1, self.vmax, self._amax_plan, jerk, None, a1)], start, end)

    def _vertical(self, q_stop: np.ndarray, height: float, lean: tuple[float, float] = (0.0, 0.0)) -> VerticalPart:
        """The straight part of ``height`` [m] above the stop ``q_stop``, leaning ``lean`` (x, y [m/m]; default
        vertical), through IK at its middle and top."""
        q_mid, q_top = self._above_cached(q_stop, height / 2, lean), self._above_cached(q_stop, height, lean)
        return vertical_part(q_stop, q_mid, q_top, height, self.vmax, self._amax_plan, lean)

    def _lean(self, q_stop: np.ndarray, q_other: np.ndarray, lean: float, along_faces: bool = False
              ) -> tuple[float, float]:
        """The lean (x, y [m/m]) of a straight part at ``q_stop``: ``lean`` toward the horizontal direction in
        which the tool would start to move on the joint-space line to ``q_other`` (the yaw joint left out: it
        turns the tool about its approach axis), rounded to 1e-3; none for a move without one. With
        ``along_faces``, only that direction's share square to the tool's closing (reference) axis at
        ``q_stop``: open fingers then slide past the faces of the object between them."""
        if lean <= 0.0:
            return (0.0, 0.0)
        dq = np.asarray(q_other, dtype=float) - q_stop
        dq[self._yj] = 0.0
        big = float(np.max(np.abs(dq)))
        if big < 1e-6:
            return (0.0, 0.0)
        p0, p1 = self.kin.tool_positions(np.stack([q_stop, q_stop + dq * (1e-4 / big)]))
        d = p1[:2] - p0[:2]
        n = float(np.hypot(d[0], d[1]))
        if n < 1e-9:
            return (0.0, 0.0)
        ux, uy = float(d[0]) / n, float(d[1]) / n
        if along_faces:
            yaw = self.kin.yaw_of(self.kin.T_tool_to_base(q_stop))  # the closing axis at (-sin, cos)
            fx, fy = math.cos(yaw), math.sin(yaw)  # along the faces, square to it in the table plane
            share = ux * fx + uy * fy
            ux, uy = share * fx, share * fy
        return (round(lean * ux, 3), round(lean * uy, 3))

    def _check_vertical_shaped(self, path: ShapedPath) -> None:
        """Every point of each straight part lies within VERTICAL_TOL of its line through its stop (vertical, or
        leaning by its ``lean``; ``VERTICAL_CHECK_POINTS`` per part, the stop first; the path and FK evaluated at
        all of them at once)."""
        intervals = path.vertical_intervals
        if not intervals:
            return
        n = K.VERTICAL_CHECK_POINTS
        ps = self.kin.tool_positions(path(np.concatenate([np.linspace(a, b, n) for a, b in intervals])))
        parts = [p for p in (path.start, path.end) if p is not None]  # in the order of vertical_intervals
        for part, vp in zip(ps.reshape(len(intervals), n, 3), parts, strict=True):
            p_stop = part[0]
            lx, ly = vp.lean
            for p in part[1:]:
                up = p[2] - p_stop[2]  # on its line the tool is lean x up sideways from the stop
                dev = math.hypot(p[0] - p_stop[0] - lx * up, p[1] - p_stop[1] - ly * up)
                if dev > K.VERTICAL_TOL:
                    raise PlanningError(f"vertical part deviates {dev * 1e3:.2f} mm from its line at "
                                        f"{(p[2] - p_stop[2]) * 1e3:.1f} mm above the stop")

def _effective(leans: Sequence[Lean], has_start: bool, has_end: bool) -> list[Lean]:
    """The distinct leaning variants of a move with or without a straight part at its start and at its end (a
    lean of an end that has none is no variant)."""
    out: list[Lean] = []
    for v in leans:
        e = Lean(v.start if has_start else 0.0, v.goal if has_end else 0.0, v.start_along_faces and has_start,
                 v.goal_along_faces and has_end)
        if e and e not in out:
            out.append(e)
    return out


def _start_key(route: Route) -> tuple[float | None, float, bool]:
    """What a route's start part depends on besides the start: its height and lean."""
    return route.start, route.lean.start, route.lean.start_along_faces


def _wrist_turn(cand: GoalCandidate, q_start: np.ndarray, yaw_joint: int) -> float:
    """|yaw joint turn| [rad] of a candidate from the start: among equally fast moves the least turn wins."""
    return abs(wrap_angle(float(cand.q_goal[yaw_joint] - q_start[yaw_joint])))
