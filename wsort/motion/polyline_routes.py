"""Blended polyline routes and RRT-Connect: the planner's fallback search, and the stop-and-go baseline's.

A part of :class:`~wsort.motion.planner.MotionPlanner` (its second layer, over
:class:`~wsort.motion.goals.GoalSearch`). Route by route — direct, longer straight parts, up-over-down
detours (``TRANSFER_HEIGHTS``) — the candidates are joined by joint-space polylines through IK waypoints
with corner blends (:mod:`wsort.motion.path`), timed (TOPP-RA, or rest to rest at every waypoint for the
baseline) and collision-checked fastest first. When every route collides, RRT-Connect between the tops of
the vertical parts, shortcut, is the last resort.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from wsort.errors import PlanningError, UnreachableError
from wsort.motion import constants as K
from wsort.motion.collision import CollisionScene, PathCheck
from wsort.motion.goals import GoalSearch
from wsort.motion.limits import lower_bound
from wsort.motion.moves import GoalCandidate, Move, PathPlan
from wsort.motion.path import BlendedPath, merge_waypoints
from wsort.motion.rrt import rrt_connect
from wsort.motion.timing import rest_to_rest, time_geometric_path
from wsort.motion.trajectory import Trajectory

logger = logging.getLogger("wsort.motion.planner")


class PolylineRoutes(GoalSearch):
    """The blended polyline routes and RRT-Connect (see the module docstring)."""

    def _move(self, name: str, q_start: np.ndarray, cand: GoalCandidate, plan: PathPlan, n_cands: int) -> Move:
        T = self.kin.T_tool_to_base(cand.q_goal)
        return Move(name=name, trajectory=plan.trajectory, duration_s=plan.trajectory.duration,
                    lower_bound_s=lower_bound(q_start, cand.q_goal, self.vmax, self.amax), planning_time_s=0.0,
                    waypoints=plan.waypoints, tool_target=(float(T[0, 3]), float(T[1, 3]), float(T[2, 3]),
                                                           self.kin.yaw_of(T)),
                    route=plan.route, candidates=n_cands,
                    timing="rest-to-rest" if self.options.stop_at_waypoints else plan.timing)

    def _routes(self, straight_start: float | None, straight_end: float | None) -> list[tuple[str, float, float | None]]:
        """(name, extra straight height, transfer height) attempts, fastest first."""
        out: list[tuple[str, float, float | None]] = [("direct", 0.0, None)]
        base = min(x for x in (straight_start, straight_end) if x is not None) if (
            straight_start is not None or straight_end is not None) else None
        if base is not None:
            for h in K.STRAIGHT_HEIGHTS:
                if h > base + 1e-9:
                    out.append((f"straight {h:.3f} m", h - base, None))
        for h in self.options.transfer_heights:
            out.append((f"over {h:.2f} m", 0.0, h))
        return out

    def _waypoints(self, q_start: np.ndarray, cand: GoalCandidate, straight_start: float | None,
                   straight_end: float | None, extra: float, transfer: float | None
                   ) -> tuple[np.ndarray, list[float], list[tuple[int, int, float]]]:
        """Waypoints, corner blends and the vertical parts to verify: (bottom index, top index, height).

        A vertical part of height ``h`` is a chain of IK waypoints every ``h / VERTICAL_PIECES`` joined by
        small blends (a joint-space line bows off the Cartesian vertical, quadratically in its length),
        topped by a segment of height ``blend_height`` that the corner blend into the transfer consumes.
        """
        hb = self.options.blend_height
        pieces = self._pieces
        W: list[np.ndarray] = [q_start]
        blends: list[float] = []
        verticals: list[tuple[int, int, float]] = []
        if straight_start is not None:
            hs = straight_start + extra
            for k in range(1, pieces + 1):
                W.append(self._above(q_start, hs * k / pieces))
                blends.append(K.VERTICAL_BLEND)
            W.append(self._above(q_start, hs + hb))
            blends.append(1.0)
            verticals.append((0, pieces, hs))
        if transfer is not None:  # up, over, down: above the start and the goal at the transfer height
            for q in (W[-1], cand.q_goal):
                z = self.kin.T_tool_to_base(q)[2, 3]
                if z < transfer:
                    W.append(self._above(q, transfer - z))
                    blends.append(K.DEFAULT_BLEND)
        if straight_end is not None:
            hs = straight_end + extra
            heights = [hs + hb] + [hs * k / pieces for k in range(pieces, 0, -1)]
            for i, h in enumerate(heights):
                W.append(self._above_cached(cand.q_goal, h))
                blends.append(1.0 if i == 0 else K.VERTICAL_BLEND)
        W.append(cand.q_goal)
        if straight_end is not None:
            verticals.append((len(W) - 1, len(W) - 1 - pieces, straight_end + extra))
        return np.array(W), blends, verticals


    def _plan_best_blended(self, name: str, q_start: np.ndarray, cands: list[GoalCandidate], scene: CollisionScene,
                           straight_end: float | None, straight_start: float | None, contacts: list[str],
                           skipped: list[str]) -> Move:
        """Blended polyline paths (for the stop-and-go baseline: stop at every waypoint), route by route —
        direct, longer straight parts, up-over-down detours — then RRT-Connect.

        On each route the candidates are taken in lower-bound order, and each is planned and timed, up to
        ``candidates_timed`` of them; a candidate whose lower bound is no less than a found duration
        cannot win and ends the route's search. The timed paths are then collision-checked fastest first:
        the first free one wins.
        """
        prefix = "" if self.options.stop_at_waypoints else "blended "
        for route_name, extra, transfer in self._routes(straight_start, straight_end):
            route = prefix + route_name
            timed: list[tuple[float, GoalCandidate, PathPlan]] = []
            for cand in cands:
                if len(timed) >= self.options.candidates_timed:
                    break
                if timed and cand.lb >= min(d for d, _, _ in timed):
                    break  # its lower bound already exceeds a found duration: it cannot win
                if not self._goal_free(cand, scene):
                    continue
                try:
                    W, blends, verticals = self._waypoints(q_start, cand, straight_start, straight_end, extra,
                                                           transfer)
                    path, Wm = self._path(W, blends, verticals)
                    plan = self._time(W, blends, path, Wm, route)
                except (PlanningError, UnreachableError) as exc:
                    logger.debug("%s: candidate skipped (%s)", name, exc)
                    skipped.append(f"{route}: {exc}")
                    continue
                timed.append((plan.trajectory.duration, cand, plan))
            for _dur, cand, plan in sorted(timed, key=lambda t: t[0]):
                check = scene.check_path(plan.path, plan.path.length)
                if check.free:
                    return self._move(name, q_start, cand, plan, len(cands))
                contacts.append(f"{route}: {check.contact}")
                self._goal_collided(cand, check, plan.path.length)  # (then the later routes pass it over)
        first = next((c for c in cands if self._goal_free(c, scene)), None)
        if self.options.rrt and first is not None:
            plan_rrt = self._rrt(q_start, first, scene, straight_start, straight_end)
            if plan_rrt is not None:
                return self._move(name, q_start, first, plan_rrt, len(cands))
            contacts.append("rrt: no path")
        why = "; ".join((contacts + skipped)[:6])
        raise PlanningError(f"{name}: no collision-free path ({why})")

    @staticmethod
    def _goal_free(cand: GoalCandidate, scene: CollisionScene) -> bool:
        """Whether the candidate's goal configuration is collision-free (checked once, when first needed)."""
        if cand.free is None:
            cand.free = not scene.in_collision(cand.q_goal)
        return cand.free

    @staticmethod
    def _goal_collided(cand: GoalCandidate, check: PathCheck, length: float) -> bool:
        """Whether a colliding ``check`` of a path of ``length`` to ``cand`` found its goal itself colliding (a
        grasp's goal is not checked on its own: its path's check starts there); then the goal is marked so,
        as :meth:`_goal_free` would have: every route of the candidate ends there."""
        if check.s < length:
            return False
        cand.free = False
        return True

    def _path(self, W: np.ndarray, blends: list[float], verticals: list[tuple[int, int, float]]
              ) -> tuple[BlendedPath, np.ndarray]:
        """The blended path through ``W`` (merged waypoints) and the merged waypoints; its vertical parts
        checked (raises :class:`PlanningError` when one deviates)."""
        Wm, bm = merge_waypoints(W, blends)
        if Wm.shape[0] < 2:
            return BlendedPath(np.stack([W[0], W[0] + 1e-9]), []), Wm
        if self.options.stop_at_waypoints:
            return BlendedPath(Wm, [0.0] * len(bm)), Wm
        path = BlendedPath(Wm, bm)
        if len(Wm) == len(W):
            # (the stop-and-go baseline moves on joint-space lines between its waypoints, as a simple
            # joint-space script does; they bow up to ~1 mm off the vertical near the base)
            self._check_vertical(path, Wm, verticals)
        return path, Wm

    def _time(self, W: np.ndarray, blends: list[float], path: BlendedPath, Wm: np.ndarray, route: str) -> PathPlan:
        """Time the path built by :meth:`_path` (``W``: the unmerged waypoints)."""
        if Wm.shape[0] < 2:
            traj = Trajectory.hold(W[-1])
        elif self.options.stop_at_waypoints:
            traj = rest_to_rest(Wm, self.vmax, self._amax_plan, self.rate_hz)
        else:
            traj = time_geometric_path(path, self.vmax, self._amax_plan, self.rate_hz)
        return PathPlan(W, tuple(blends), path, traj, route)

    def _check_vertical(self, path: BlendedPath, W: np.ndarray, verticals: list[tuple[int, int, float]]) -> None:
        """Every point of each vertical part (waypoints ``bottom`` to ``top``, height ``h``) lies within
        VERTICAL_TOL of the vertical line through its bottom, the stop."""
        s_nodes = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(W, axis=0), axis=1))])
        for bottom, top, h in verticals:
            p_bottom = self.kin.T_tool_to_base(W[bottom])[:3, 3]
            lo, hi = sorted((bottom, top))
            ss = np.linspace(s_nodes[lo], s_nodes[hi], K.VERTICAL_CHECK_POINTS * (hi - lo))
            for p in self.kin.tool_positions(path(ss)):
                if p[2] - p_bottom[2] > h + 1e-6:
                    continue  # in the blend part above the straight part
                dev = math.hypot(p[0] - p_bottom[0], p[1] - p_bottom[1])
                if dev > K.VERTICAL_TOL:
                    raise PlanningError(f"vertical segment deviates {dev * 1e3:.2f} mm from its line at "
                                        f"{(p[2] - p_bottom[2]) * 1e3:.1f} mm above the stop")

    def _rrt(self, q_start: np.ndarray, cand: GoalCandidate, scene: CollisionScene, straight_start: float | None,
             straight_end: float | None) -> PathPlan | None:
        """RRT-Connect between the tops of the vertical parts, shortcut, then blended and timed."""
        W, blends, verticals = self._waypoints(q_start, cand, straight_start, straight_end, 0.0, None)
        pieces = self._pieces
        n_chain = pieces + 1  # waypoints of a vertical part above its stop, its top included
        head = list(W[:n_chain + 1]) if straight_start is not None else [W[0]]  # start .. top of the lift
        tail = list(W[-(n_chain + 1):]) if straight_end is not None else [W[-1]]  # top of the descent .. goal
        mid = rrt_connect(head[-1], tail[0], scene.in_collision, self.kin.lower, self.kin.upper, self._rng)
        if mid is None:
            return None
        mid = _shortcut(mid, scene, self._rng)
        Wr = np.array(head[:-1] + list(mid) + tail[1:])
        head_blends = [K.VERTICAL_BLEND] * pieces + [1.0] if straight_start is not None else []
        tail_blends = [1.0] + [K.VERTICAL_BLEND] * pieces if straight_end is not None else []
        # corners: head interior and its top, the RRT path's interior, the tail's top and interior
        n_mid = len(Wr) - 2 - len(head_blends) - len(tail_blends)
        br = head_blends + [K.DEFAULT_BLEND] * n_mid + tail_blends
        vr = []
        if straight_start is not None:
            vr.append((0, pieces, verticals[0][2]))
        if straight_end is not None:
            vr.append((len(Wr) - 1, len(Wr) - 1 - pieces, verticals[-1][2]))
        try:
            path, Wm = self._path(Wr, br, vr)
            if not scene.check_path(path, path.length).free:
                return None
            return self._time(Wr, br, path, Wm, "rrt")
        except PlanningError:
            return None


def _shortcut(path: list[np.ndarray], scene: CollisionScene, rng: np.random.Generator,
              tries: int = 60) -> list[np.ndarray]:
    """Random shortcutting: replace a sub-path by its straight joint-space segment when that is free."""
    pts = list(path)
    for _ in range(tries):
        if len(pts) < 3:
            break
        i, j = sorted(rng.choice(len(pts), 2, replace=False))
        if j - i < 2:
            continue
        seg = BlendedPath(np.stack([pts[i], pts[j]]), [])
        if scene.check_path(seg, seg.length).free:
            pts = pts[:i + 1] + pts[j:]
    return pts

