"""Pick-and-place motion planning: grasp and place poses, shaped paths, collision checks, TOPP-RA timing.

A *move* runs between two stops, where the gripper acts (or the arm waits for a capture). Each move is one
joint-space path, so the arm does not stop on the way, timed by TOPP-RA (:mod:`wsort.motion.timing`):

* pick: ``q_start`` -> [vertical retreat if the start is a pose near the table] -> above the cube ->
  straight vertical descent -> grasp (fingers open, ready to close);
* place: grasp -> straight vertical lift -> over a pad slot -> straight vertical descent -> release;
* to: ``q_start`` -> [vertical retreat] -> ``q_goal``.

The path is *shaped* (:mod:`wsort.motion.shaping`): the straight vertical parts near the table are curves
through IK solutions (within ``VERTICAL_TOL`` of the vertical line, checked by forward kinematics), and
between their tops ruckig's time-optimal, time-synchronised joint profile joins their states, through a via
state whose tool is raised to the transfer height. The waist, which usually limits a transfer, thus turns
bang-bang from the moment the vertical part ends. The figure of merit is the duration over
:func:`~wsort.motion.limits.lower_bound`, the slowest joint's rest-to-rest bang-bang time between the stops.

The planner is built in layers, one concept per module:

* :mod:`wsort.motion.moves` — :class:`PlannerOptions`, :class:`Move` and the searches' records;
* :mod:`wsort.motion.goals` — goal candidates: every IK branch x tool yaw (a cube looks the same every
  90 deg) or wrist turn (on a pad the yaw is free), ranked by lower bound;
* :mod:`wsort.motion.polyline_routes` — blended polyline routes and RRT-Connect: the fallback, and the
  stop-and-go baseline's search;
* :mod:`wsort.motion.shaped_search` — the best-first search over (candidate, route) of shaped paths,
  re-shaped where a path collides; only the winner is timed by TOPP-RA;
* here — the cell's scene, pick / place / descent / free moves, and which search runs
  (:meth:`MotionPlanner._plan_best`). When no shaped path is free, the polyline routes, then RRT-Connect;
  only if they fail too is :class:`~wsort.errors.PlanningError` raised.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
import time
from collections.abc import Mapping, Sequence

import numpy as np

from wsort.config import Box2D, Cell
from wsort.errors import PlanningError, UnreachableError
from wsort.motion import constants as K
from wsort.motion.arm_collision import arm_collision_model, carried_cube
from wsort.motion.collision import (
    CollisionScene,
    Obstacle,
    cell_obstacles,
    cube_obstacle,
)
from wsort.motion.goals import AnyYawGoals, VerifiedSolutions
from wsort.motion.kinematics import arm_kinematics, capture_configuration
from wsort.motion.limits import lower_bound, lower_bound_matrix
from wsort.motion.moves import GoalCandidate, Move, PathPlan, PlannerOptions, Timing, ToolAction, wrap_angle
from wsort.motion.shaped_search import Lean, ShapedSearch
from wsort.robots.derived import arm_azimuth

logger = logging.getLogger(__name__)


class MotionPlanner(ShapedSearch):
    """Plans pick, place and free moves of one cell's arm.

    Args:
        cell: The cell (limits, pads, cube, gripper); use ``cell.with_limits`` for ``--vmax``/``--amax``.
        options: Planner settings; ``None`` for the defaults.
    """

    def __init__(self, cell: Cell, options: PlannerOptions | None = None,
                 places: Mapping[str, Box2D] | None = None) -> None:
        self.cell = cell
        self.options = options if options is not None else PlannerOptions()
        # where objects go, by name: the cell's pads (by colour), or the boxes of a sorting rule (rules.yaml)
        self.places: dict[str, Box2D] = ({n: pad.area for n, pad in cell.pads.items()} if places is None
                                         else dict(places))
        o = self.options
        self.kin = arm_kinematics(cell.robot)
        self.facts = self.kin.facts
        self.arm = arm_collision_model(cell.robot)
        self.vmax = np.array(cell.limits.velocity) * o.velocity_scale  # [rad/s]
        self.amax = np.array(cell.limits.acceleration) * o.acceleration_scale  # [rad/s^2]
        self._amax_plan = self.amax  # the limits a move is planned with (lower for the wrist while carrying)
        self._jerk_plan = math.inf  # the shaping jerk limit of a move (finite while carrying)
        self._amax_carry = self.amax * np.where(np.isin(np.arange(len(self.amax)), self.facts.wrist_joints),
                                                K.CARRY_WRIST_ACCEL_SCALE, 1.0)
        self._yj = self.facts.yaw_joint  # the joint that turns the tool about its approach axis
        self._not_yj = np.delete(np.arange(len(self.amax)), self._yj)  # the other joints' indices
        self.rate_hz = cell.sim_rate_hz
        grasp = o.grasp_height if o.grasp_height is not None else cell.cube.edge - cell.tool.grasp_depth
        self.z_grasp = grasp  # [m]
        self.z_release = cell.pad_thickness + K.RELEASE_CLEARANCE + grasp  # [m]
        self._carried = carried_cube(cell.cube.edge, grasp)
        period = cell.tool.yaw_period("cube")  # tool yaws that grasp a cube the same (None: any yaw)
        self._grasp_yaw_count = None if period is None else max(1, round(2 * math.pi / period))
        self._grasp_yaw_period = period
        self._rng = np.random.default_rng(K.RRT_SEED)
        self._above_memo: dict[tuple[tuple[float, ...], float, float, float], np.ndarray] = {}  # see _above_cached
        self._any_yaw_memo: dict[tuple[float, float, float], VerifiedSolutions | None] = {}  # see _any_yaw_solutions
        # IK waypoints per vertical part: the baseline stops only at the key waypoints
        self._pieces = 1 if o.stop_at_waypoints else K.VERTICAL_PIECES

    # ------------------------------------------------------------------ scene helpers
    def obstacles(self, cubes: Sequence[tuple[str, float, float, float]] = (),
                  extra: Sequence[Obstacle] = ()) -> list[Obstacle]:
        """The table, the pads, the other places (a rule's boxes: flat mats, as thick as a pad), cubes (name, x [m],
        y [m], yaw [rad]) inflated by the margin, and ``extra``."""
        edge, m = self.cell.cube.edge, self.options.inflation
        flat = [Obstacle(f"place {n}", (*a.center, self.cell.pad_thickness / 2), (*a.size, self.cell.pad_thickness)
                         ).inflated(K.TABLE_MARGIN) for n, a in self.places.items() if n not in self.cell.pads]
        return (cell_obstacles(self.cell) + flat + [cube_obstacle(n, x, y, yaw, edge, m) for n, x, y, yaw in cubes]
                + list(extra))

    def capture_configuration(self, q_near: np.ndarray | None = None) -> np.ndarray:
        """Joint configuration [rad] of the capture pose (the IK solution nearest ``q_near``, default home)."""
        return capture_configuration(self.cell, self.kin, q_near)

    def grasp_goals(self, q_start: np.ndarray, x: float, y: float, z: float | None = None, yaw: float = 0.0
                    ) -> np.ndarray:
        """Every goal configuration [rad] of a top-down grasp at (x, y, z) [m] (default z: the grasp height)
        with the cube's ``yaw`` [rad] (and every yaw the tool's symmetry makes the same), shape (K, n), fastest
        from ``q_start`` first. Collisions are not checked.

        Raises:
            UnreachableError: No IK branch inside the joint limits.
        """
        z = self.z_grasp if z is None else z
        what = f"grasp at ({x:.3f}, {y:.3f}, {z:.3f}) m"
        return np.array([c.q_goal for c in self._grasp_candidates(q_start, x, y, z, yaw, what)])

    def release_goals(self, q_start: np.ndarray, x: float, y: float) -> np.ndarray:
        """Every goal configuration [rad] of a release over (x, y) [m] at any yaw, shape (K, n), fastest first.

        Raises:
            UnreachableError: No IK branch inside the joint limits.
        """
        cands = self._candidates(q_start, x, y, self.z_release, None, f"release at ({x:.3f}, {y:.3f}) m",
                                 self._free_wrists(q_start))
        return np.array([c.q_goal for c in cands])

    # ------------------------------------------------------------------ public planning API
    def plan_pick(self, q_start: np.ndarray, x: float, y: float, yaw: float,
                  obstacles: Sequence[Obstacle] | None = None,
                  released: tuple[float, float, float] | None = None) -> Move:
        """Plan from ``q_start`` to the grasp of a cube at (x, y) [m] with ``yaw`` [rad].

        The move ends at rest at the grasp pose, fingers open, ready to close. ``obstacles`` must not
        contain the cube being picked (it is modelled here, shrunk, so the fingers may straddle it).
        A start near the table pointing down (e.g. just after a release) first retreats vertically.

        Args:
            released: The cube just released between the open fingers at the start, (x [m], y [m], yaw
                [rad]), resting on a pad: modelled shrunk (the fingers straddle it) as in :meth:`plan_to`.

        Raises:
            UnreachableError: No grasp inside the joint limits (the caller may skip the cube).
            PlanningError: No collision-free, limit-respecting trajectory found.
        """
        t0 = time.perf_counter()
        q_start = np.asarray(q_start, dtype=float)
        name = f"pick ({x:.3f}, {y:.3f}) yaw {math.degrees(yaw):.0f} deg"
        obstacles = self.obstacles() if obstacles is None else list(obstacles)
        target = self.target_obstacle(x, y, yaw)
        if released is not None:
            obstacles.append(self.released_obstacle(released))
        scene = CollisionScene(self.arm, obstacles, None, target)
        cands = self._grasp_candidates(q_start, x, y, self.z_grasp, yaw, f"grasp of cube at ({x:.3f}, {y:.3f}) m")
        move = self._plan_best(name, q_start, cands, scene, x, y, self.z_grasp,
                               straight_end=self.options.approach_straight,
                               straight_start=self.options.retreat_straight if self._near_table(q_start) else None,
                               leans=self._pick_leans())
        return self._finish(move, t0, "grip")

    def plan_place(self, q_start: np.ndarray, pad_color: str, obstacles: Sequence[Obstacle] | None = None,
                   carried: bool = True, xy: tuple[float, float] | None = None, then: np.ndarray | None = None
                   ) -> Move:
        """Plan from a grasp ``q_start`` to the release pose above the place ``pad_color`` (a pad's colour, or the
        name of another of :attr:`places`).

        Lifts straight up, moves over a free slot of the pad (the one reached fastest, unless ``xy``
        [m] is given), descends straight and stops with the cube ``RELEASE_CLEARANCE`` above the pad.

        Args:
            then: Where the arm may go next, configurations [rad] of shape (k, n) (e.g. the next cube's
                :meth:`grasp_goals`): the slot and wrist turn are then the ones of least design time plus the
                least bang-bang bound from the release to one of them (:meth:`_best_shaped`), as the task's
                best bound chains its stops, not the fastest release alone.

        Raises:
            UnreachableError: No slot of the pad is reachable.
            PlanningError: Unknown pad, or no collision-free trajectory found.
        """
        t0 = time.perf_counter()
        if pad_color not in self.places:
            raise PlanningError(f"unknown place {pad_color!r}; places: {', '.join(self.places)}")
        q_start = np.asarray(q_start, dtype=float)
        obstacles = self.obstacles() if obstacles is None else list(obstacles)
        scene = CollisionScene(self.arm, obstacles, self._carried if carried else None)
        pad = self.places[pad_color]
        if xy is not None:
            slot_sets = [[xy]]
        else:
            # the waist usually dominates a transfer: the slots it reaches soonest first (see _slot_candidates)
            az = self.kin.azimuth_of(q_start)

            def by_waist(slots: list[tuple[float, float]]) -> list[tuple[float, float]]:
                return sorted(slots, key=lambda p: abs(wrap_angle(arm_azimuth(np.asarray(p), self.facts.azimuth_axis_xy) - az)))

            # the centre and, per axis, the places nearest the edges where a cube lies wholly on the pad (a small
            # box, e.g. a taught container: fewer places, down to its centre alone)
            reach = [max(h - self.cell.cube.edge / 2 - K.PAD_SLOT_MARGIN, 0.0) for h in (pad.size[0] / 2, pad.size[1] / 2)]
            grid = list(dict.fromkeys((pad.center[0] + dx, pad.center[1] + dy) for dx in (0.0, reach[0], -reach[0])
                                      for dy in (0.0, reach[1], -reach[1])))
            # a pad whose grid is full (many cubes of one colour) still has room between them: a denser grid then
            half = self.cell.cube.edge / 2 + K.DENSE_SLOT_INSET
            dense = [(float(x), float(y)) for x in np.arange(pad.x[0] + half, pad.x[1] - half + 1e-9, K.DENSE_SLOT_STEP)
                     for y in np.arange(pad.y[0] + half, pad.y[1] - half + 1e-9, K.DENSE_SLOT_STEP)]
            slot_sets = [by_waist(grid), by_waist(dense)]
        nxt = None if then is None or not len(then) else np.atleast_2d(np.asarray(then, dtype=float))
        cands = self._slot_candidates(q_start, pad_color, slot_sets, obstacles if carried else None, scene, nxt)
        T = self.kin.T_tool_to_base(q_start)
        lift = (T[0, 3], T[1, 3], T[2, 3]) if self.kin.points_down(T) else None
        lean = self.options.carry_straight_lean if carried else self.options.straight_lean
        if carried:  # see CARRY_WRIST_ACCEL_SCALE and SHAPING_JERK
            self._amax_plan, self._jerk_plan = self._amax_carry, self.options.jerk
        try:
            move = self._plan_best(f"place on {pad_color}", q_start, cands, scene, None, None, self.z_release,
                                   straight_end=self.options.release_straight,
                                   straight_start=self.options.lift_straight if lift is not None else None,
                                   group_wrists=True, leans=[Lean(lean, lean)])
        finally:
            self._amax_plan, self._jerk_plan = self.amax, math.inf
        return self._finish(move, t0, "release")

    def _slot_candidates(self, q_start: np.ndarray, pad_color: str, slot_sets: list[list[tuple[float, float]]],
                         placed: Sequence[Obstacle] | None, scene: CollisionScene, nxt: np.ndarray | None
                         ) -> list[GoalCandidate]:
        """The goals of a place over the first of ``slot_sets`` (lists of (x, y) [m], nearest by waist turn first)
        that has a free slot, ranked by lower bound plus ``after`` (the least bound to one of ``nxt``).

        The goals of the first ``PAD_SLOTS_RANKED`` slots not certainly blocked by ``placed`` are ranked by
        their slot's best goal; those of the first ``PAD_SLOTS_SOLVED`` slots in that ranking with a free goal
        are planned. A slot counts once one of its goals is collision-free; the goals after that one are
        checked only if the search is about to shape them (see :meth:`_best_shaped`), colliding ones before it
        are dropped."""
        cands: list[GoalCandidate] = []
        wrists = self._free_wrists(q_start)
        for slots in slot_sets:
            # the goals of the first PAD_SLOTS_RANKED reachable slots not certainly blocked, solved together
            ranked: list[tuple[float, AnyYawGoals, np.ndarray]] = []  # (least lb plus after, the goals, after [s])
            todo = iter(p for p in slots if placed is None or not self._slot_blocked(p[0], p[1], placed))
            while len(ranked) < K.PAD_SLOTS_RANKED:
                batch = list(itertools.islice(todo, K.PAD_SLOTS_RANKED - len(ranked)))
                if not batch:
                    break
                for got in self._any_yaw_goals(q_start, batch, self.z_release, wrists,
                                               lambda p: f"{pad_color} pad at ({p[0]:.3f}, {p[1]:.3f}) m"):
                    if isinstance(got, AnyYawGoals):
                        after = (np.zeros(len(got.q)) if nxt is None else
                                 lower_bound_matrix(got.q, nxt, self.vmax, self.amax).min(axis=1))
                        ranked.append((float(np.min(got.lb + after)), got, after))
            ranked.sort(key=lambda r: r[0])
            n_free = 0
            for _key, slot, after in ranked:
                if n_free >= K.PAD_SLOTS_SOLVED:
                    break
                got_c = slot.candidates()
                for c, a in zip(got_c, after.tolist(), strict=True):
                    c.free, c.after = None, a
                for i, c in enumerate(got_c):
                    if self._goal_free(c, scene):
                        n_free += 1
                        cands.extend(got_c[i:])
                        break
            if cands:
                break
        if not cands:
            raise UnreachableError(f"placing on the {pad_color} pad", "no free slot reachable inside the joint "
                                   "limits")
        cands.sort(key=lambda c: c.lb + c.after)
        return cands

    def plan_descent(self, q_start: np.ndarray, x: float, y: float, z: float, yaws: Sequence[float],
                     obstacles: Sequence[Obstacle], target: Obstacle | None = None, name: str = "descent") -> Move:
        """Plan from ``q_start`` to a top-down tool pose at (x, y, z) [m] with one of ``yaws`` [rad], ending in a
        straight vertical descent of ``approach_straight`` (e.g. beside a cube to push it; no tool action).

        Args:
            target: An object beside the goal that the whole arm must clear, fingers included (e.g. the cube
                about to be pushed), or ``None``.

        Raises:
            UnreachableError: No IK branch of the pose inside the joint limits.
            PlanningError: No collision-free, limit-respecting trajectory found.
        """
        t0 = time.perf_counter()
        q_start = np.asarray(q_start, dtype=float)
        scene = CollisionScene(self.arm, list(obstacles), None, target)
        cands = self._candidates(q_start, x, y, z, list(yaws), f"{name} at ({x:.3f}, {y:.3f}, {z:.3f}) m", None)
        move = self._plan_best(name, q_start, cands, scene, x, y, z, straight_end=self.options.approach_straight,
                               straight_start=self.options.retreat_straight if self._near_table(q_start) else None)
        return self._finish(move, t0, None)

    def plan_to(self, q_start: np.ndarray, q_goal: np.ndarray, obstacles: Sequence[Obstacle] | None = None,
                carried: bool = False, name: str = "move",
                released: tuple[float, float, float] | None = None, between: Obstacle | None = None) -> Move:
        """Plan from ``q_start`` to ``q_goal`` (e.g. the capture pose), retreating vertically first when
        ``q_start`` is a top-down pose near the table.

        Args:
            released: The cube just released between the fingers at the start, (x [m], y [m], yaw [rad]):
                modelled shrunk like a pick's target (the open fingers straddle it) instead of being in
                ``obstacles``.
            between: An object between the open fingers at the start, modelled as given (e.g. a cube just pushed,
                shrunk: a finger rests on its face); instead of ``released``.

        Raises:
            PlanningError: No collision-free trajectory found.
        """
        t0 = time.perf_counter()
        q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
        obstacles = self.obstacles() if obstacles is None else list(obstacles)
        target = between if between is not None else self.released_obstacle(released) if released is not None else None
        scene = CollisionScene(self.arm, obstacles, self._carried if carried else None, target)
        Tg = self.kin.T_tool_to_base(q_goal)
        cand = GoalCandidate(q_goal, lower_bound(q_start, q_goal, self.vmax, self.amax), self.kin.yaw_of(Tg))
        near = self._near_table(q_start)
        move = self._plan_best(name, q_start, [cand], scene, None, None, float(Tg[2, 3]), straight_end=None,
                               straight_start=self.options.retreat_straight if near else None)
        return self._finish(move, t0, None)

    def target_obstacle(self, x: float, y: float, yaw: float) -> Obstacle:
        """The cube to pick at (x, y) [m] with ``yaw`` [rad] as a pick models it: shrunk by ``TARGET_SHRINK`` (the
        open fingers straddle it), its top lowered by the tool's press into it (:meth:`_lowered`)."""
        return self._lowered(cube_obstacle("target cube", x, y, yaw, self.cell.cube.edge, -K.TARGET_SHRINK))

    def released_obstacle(self, released: tuple[float, float, float]) -> Obstacle:
        """The cube just released between the open fingers: grown sideways by ``RELEASED_MARGIN`` (it may
        settle a little off where it was let go, and the fingers must not brush it as they leave), but
        shrunk at its top like a pick's target (the palm is a few millimetres above it)."""
        rx, ry, ryaw = released
        e, m, shrink = self.cell.cube.edge, K.RELEASED_MARGIN, K.TARGET_SHRINK
        return self._lowered(Obstacle("released cube", (rx, ry, self.cell.pad_thickness + e / 2),
                                      (e + 2 * m, e + 2 * m, e - 2 * shrink), ryaw))

    def _lowered(self, box: Obstacle) -> Obstacle:
        """``box`` (the cube the tool grasps or has just let go) with its top lowered by how far the tool
        presses into an object's top at a grasp (a suction cup's compression; nothing for fingers)."""
        d = self.cell.tool.top_contact_depth
        if d <= 0:
            return box
        (cx, cy, cz), (sx, sy, sz) = box.center, box.size
        return dataclasses.replace(box, center=(cx, cy, cz - d / 2), size=(sx, sy, max(sz - d, 1e-6)))

    def _slot_blocked(self, x: float, y: float, obstacles: Sequence[Obstacle]) -> bool:
        """Whether a carried cube released over (x, y) [m] certainly overlaps one of ``obstacles`` (e.g. a
        cube already placed there), at every yaw and on every IK branch: then every goal of the slot
        collides, and the slot can be passed over without solving its IK.

        Conservative: the carried box contains the ball inscribed in it, of radius half its least edge
        (whatever its tilt); a goal's tool frame is within ``GOAL_POSITION_TOL`` of the slot and its
        approach axis within ``GOAL_DOWN_TOL`` of straight down (:meth:`_candidates` checks both), so the
        box centre is within ``slack`` of the point ``offset`` below the release. The slot is blocked when
        that ball's horizontal disk, shrunk by ``slack``, overlaps the footprint of an obstacle (a box turned
        about the vertical only) whose height range contains the centre height with ``slack`` to spare.
        """
        box = self._carried
        tilt = math.sqrt(1.0 - (1.0 - K.GOAL_DOWN_TOL) ** 2)  # sine of the largest tilt of an accepted goal
        slack = K.GOAL_POSITION_TOL + abs(box.offset) * tilt  # [m]
        radius = min(box.size) / 2 - slack  # [m]
        zc = self.z_release - box.offset  # [m] the box centre: ``offset`` along the downward approach axis
        for ob in obstacles:
            (cx, cy, cz), (sx, sy, sz) = ob.center, ob.size
            if not cz - sz / 2 < zc - slack < zc + slack < cz + sz / 2:
                continue
            c, s = math.cos(ob.yaw), math.sin(ob.yaw)
            u, v = c * (x - cx) + s * (y - cy), -s * (x - cx) + c * (y - cy)  # in the box's own axes
            if math.hypot(max(abs(u) - sx / 2, 0.0), max(abs(v) - sy / 2, 0.0)) < radius:
                return True
        return False

    def _near_table(self, q: np.ndarray) -> bool:
        """The tool points down close to the table: leave vertically."""
        T = self.kin.T_tool_to_base(q)
        return self.kin.points_down(T) and T[2, 3] < K.NEAR_TABLE_Z

    def _plan_best(self, name: str, q_start: np.ndarray, cands: list[GoalCandidate], scene: CollisionScene,
                   x: float | None, y: float | None, z: float, straight_end: float | None,
                   straight_start: float | None, group_wrists: bool = False,
                   leans: Sequence[Lean] = ()) -> Move:
        """The fastest collision-free move to one of ``cands`` (ranked by lower bound); ``leans``: the leaning
        variants of the shaped paths' straight parts tried (:meth:`ShapedSearch._best_shaped`).

        The shaped search first; when it finds nothing within ``SHAPED_CHECKS``, the blended polyline routes
        (longer straight parts, up-over-down detours) and RRT-Connect (:meth:`_plan_best_blended`).
        """
        contacts: list[str] = []
        skipped: list[str] = []
        if not self.options.stop_at_waypoints:
            found = self._best_shaped(q_start, cands, scene, straight_start, straight_end, contacts, skipped,
                                      group_wrists, leans)
            if found is not None:
                cand, plan = found
                return self._move(name, q_start, cand, plan, len(cands))
            logger.debug("%s: no free shaped path in %d checks; blended routes next", name, K.SHAPED_CHECKS)
        return self._plan_best_blended(name, q_start, cands, scene, straight_end, straight_start, contacts,
                                       skipped)

    def _pick_leans(self) -> list[Lean]:
        """A pick's leaning variants. A two-finger gripper: the descent onto the object alone, and with the
        retreat from a release too, both along the fingers' faces by ``approach_lean`` (over 120 picks from a
        release, A-E to every pad, the fastest free of the two took 3.9 % less design time than vertical parts;
        the descent alone 3.0 %, with the retreat leaning ``straight_lean`` in any direction as the second
        variant 3.4 %; in physics, against that second variant, random 0-19 took 0.1 % less time, 2026-12-20).
        A suction cup: the retreat alone, by ``straight_lean`` (its descent ends on the object's top)."""
        s, a = self.options.straight_lean, self.options.approach_lean
        if self.cell.tool.kind != "two_finger" or a <= 0:
            return [Lean(s, 0.0)] if s > 0 else []
        return [Lean(0.0, a, goal_along_faces=True), Lean(a, a, True, True)]

    def _finish(self, move: Move, t0: float, action: ToolAction | None) -> Move:
        return dataclasses.replace(move, planning_time_s=time.perf_counter() - t0, tool_after=action,
                                   tool_s=self.cell.tool.actuation_time if action else 0.0)


__all__ = ["GoalCandidate", "Move", "MotionPlanner", "PathPlan", "PlannerOptions", "Timing", "ToolAction"]
