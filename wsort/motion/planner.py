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

Grasp and place poses: a cube looks the same every 90 deg, so every tool yaw ``yaw + k 90 deg`` and every
IK branch (elbow-up with the wrist down, and the forearm rolled over with the wrist flipped) is a
candidate. For a top-down tool these differ only in the forearm roll, the wrist angle's sign and the wrist
rotation (the wrist rotation axis is the vertical approach axis), so one IK solve gives them all. On a
pad the yaw is free: the wrist is turned by each of ``PLACE_WRIST_TURNS`` (beside placed cubes the open
fingers may fit only turned), over the free slots the waist reaches soonest.

The search (:meth:`MotionPlanner._best_shaped`) is best-first over (candidate, route): candidates are
shaped in order of lower bound while they could still beat the best design time found, and checked for
collisions in order of design time. A path that collides is re-shaped where the contact was: a longer
straight part at that end (``STRAIGHT_HEIGHTS``), the via state moved toward it, or a higher transfer
(``TRANSFER_HEIGHTS``). Only the winner is timed by TOPP-RA. When no shaped path is free, an RRT-Connect
search in joint space with shortcutting is the last resort (its path blended, :mod:`wsort.motion.path`);
only if it fails too is :class:`~wsort.errors.PlanningError` raised. The stop-and-go baseline keeps the
blended polyline search, each segment timed rest to rest.
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
import logging
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from wsort.config import Box2D, Cell
from wsort.errors import PlanningError, UnreachableError
from wsort.motion import constants as K
from wsort.motion.collision import (
    CollisionScene,
    Obstacle,
    arm_collision_model,
    carried_cube,
    cell_obstacles,
    cube_obstacle,
)
from wsort.motion.kinematics import arm_kinematics, capture_configuration
from wsort.motion.limits import check_limits, lower_bound, lower_bound_many
from wsort.motion.path import BlendedPath, merge_waypoints
from wsort.motion.rrt import rrt_connect
from wsort.motion.shaping import ShapedPath, VerticalPart, ruckig_segment, vertical_part
from wsort.motion.timing import rest_to_rest, time_geometric_path
from wsort.motion.trajectory import Trajectory
from wsort.robots.derived import arm_azimuth

logger = logging.getLogger(__name__)

ToolAction = Literal["grip", "release"]
Timing = Literal["toppra", "design", "rest-to-rest"]


@dataclass(frozen=True)
class PlannerOptions:
    """Settings of :class:`MotionPlanner` (all optional).

    Attributes:
        velocity_scale: Factor on every joint velocity limit (the MoveIt-defaults baseline uses 0.1).
        acceleration_scale: Factor on every joint acceleration limit.
        stop_at_waypoints: The stop-and-go baseline: time each segment rest to rest, no blends.
        approach_straight: Straight vertical descent onto a cube [m] (pad tips clear its top above it).
        lift_straight: Straight vertical lift of a gripped cube off the table [m].
        release_straight: Straight vertical descent of a carried cube onto a pad [m].
        retreat_straight: Straight vertical retreat of open fingers from a released cube [m].
        clear_height: Least tool height [m] at the middle of a shaped transfer (over the table's cubes).
        jerk: Jerk limit of the shaping profiles while carrying a cube [rad/s^3] (``math.inf``: accelerations
            change in steps, as in every move without a cube).
        blend_height: Vertical travel above a straight part in which a corner blend may turn [m].
        grasp_height: Tool frame above the table top at a grasp [m] (``None``: the object's height less the
            tool's ``grasp_depth``).
        inflation: Margin by which :meth:`MotionPlanner.obstacles` inflates cubes [m].
        transfer_heights: Tool heights [m] of the up-over-down detours, tried in turn.
        candidates_timed: Grasp / place candidates fully timed per attempt.
        rrt: Whether to fall back to RRT-Connect when every detour collides.
    """

    velocity_scale: float = 1.0
    acceleration_scale: float = 1.0
    stop_at_waypoints: bool = False
    approach_straight: float = K.APPROACH_STRAIGHT_MIN
    lift_straight: float = K.LIFT_STRAIGHT
    release_straight: float = K.RELEASE_STRAIGHT
    retreat_straight: float = K.RETREAT_STRAIGHT
    clear_height: float = K.CLEAR_HEIGHT
    jerk: float = K.SHAPING_JERK
    blend_height: float = K.BLEND_HEIGHT
    grasp_height: float | None = None
    inflation: float = K.CUBE_INFLATION
    transfer_heights: tuple[float, ...] = K.TRANSFER_HEIGHTS
    candidates_timed: int = K.CANDIDATES_TIMED
    rrt: bool = True


@dataclass(frozen=True)
class Move:
    """One planned motion between two stops.

    Attributes:
        name: e.g. ``"pick (0.170, 0.100)"``.
        trajectory: The timed joint trajectory (starts and ends at rest).
        duration_s: Arm motion time [s] (the tool's actuation comes after it).
        lower_bound_s: Slowest joint's bang-bang time between the two stops [s].
        planning_time_s: Wall-clock planning time [s].
        waypoints: Joint waypoints of the path [rad], shape (M, n).
        tool_target: Tool pose at the end (x [m], y [m], z [m], yaw [rad]).
        tool_after: Tool action at the end (``"grip"``: close the fingers or switch the vacuum on;
            ``"release"``), or ``None``.
        tool_s: Modelled tool actuation time after the motion [s].
        route: How the path was found: ``"direct"``; after a collision e.g. ``"straight start 3 mm, end 20 mm,
            over 0.05 m at 0.60"``, ``"blended over 0.12 m"``, ``"rrt"``.
        candidates: Grasp/place candidates considered (for a place: not counting goals found colliding).
        timing: What timed the path: ``"toppra"``, ``"design"`` (the shaped path's own ruckig timing, when
            TOPP-RA finds no parametrization) or ``"rest-to-rest"`` (the stop-and-go baseline).
    """

    name: str
    trajectory: Trajectory
    duration_s: float
    lower_bound_s: float
    planning_time_s: float
    waypoints: np.ndarray
    tool_target: tuple[float, float, float, float]
    tool_after: ToolAction | None = None
    tool_s: float = 0.0
    route: str = "direct"
    candidates: int = 1
    timing: Timing = "toppra"

    @property
    def ratio(self) -> float:
        """duration / lower bound (the figure of merit; 1.0 for a move that does not move)."""
        return self.duration_s / self.lower_bound_s if self.lower_bound_s > 0 else 1.0

    @property
    def total_s(self) -> float:
        """Motion plus tool time [s]."""
        return self.duration_s + self.tool_s


@dataclass
class _Candidate:
    q_goal: np.ndarray
    lb: float
    yaw: float
    # False: the goal configuration collides; None: a place goal not checked yet (checked when the search
    # is about to shape it); True: checked free, or not filtered (a grasp's goal is checked with its path)
    free: bool | None = True


@dataclass(frozen=True)
class _Plan:
    waypoints: np.ndarray
    blends: tuple[float, ...]
    path: BlendedPath | ShapedPath
    trajectory: Trajectory
    route: str
    timing: Timing = "toppra"


@dataclass(frozen=True)
class _Route:
    """How a shaped move gets past obstacles: its straight vertical parts [m] (``None``: that end is not a
    stop near the table), the least tool height [m] of its transfer's via state and where in the transfer
    (fraction of its time) that via state is."""

    start: float | None
    end: float | None
    transfer_z: float
    via_at: float = K.VIA_AT
    changes: int = 0

    @property
    def name(self) -> str:
        if self.changes == 0:
            return "direct"
        parts = [f"{k} {h * 1e3:.0f} mm" for k, h in (("start", self.start), ("end", self.end)) if h is not None]
        return f"straight {', '.join(parts)}, over {self.transfer_z:.2f} m at {self.via_at:.2f}"

    def successors(self, where: str, transfer_heights: Sequence[float]) -> list[_Route]:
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
                out.append(dataclasses.replace(self, changes=self.changes + 1, **{where: longer[0]}))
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


class MotionPlanner:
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
        self.rate_hz = cell.sim_rate_hz
        grasp = o.grasp_height if o.grasp_height is not None else cell.cube.edge - cell.tool.grasp_depth
        self.z_grasp = grasp  # [m]
        self.z_release = cell.pad_thickness + K.RELEASE_CLEARANCE + grasp  # [m]
        self._carried = carried_cube(cell.cube.edge, grasp)
        period = cell.tool.yaw_period("cube")  # tool yaws that grasp a cube the same (None: any yaw)
        self._grasp_yaw_count = None if period is None else max(1, round(2 * math.pi / period))
        self._grasp_yaw_period = period
        self._rng = np.random.default_rng(K.RRT_SEED)
        self._above_memo: dict[tuple[tuple[float, ...], float], np.ndarray] = {}  # see _above_cached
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

    def _grasp_candidates(self, q_start: np.ndarray, x: float, y: float, z: float, yaw: float, what: str
                          ) -> list[_Candidate]:
        """The grasp candidates: yaw + k x the tool's yaw period, or any yaw (free yaw-joint turns)."""
        if self._grasp_yaw_count is None:  # any yaw grasps it: the tool turns as little as it can
            return self._candidates(q_start, x, y, z, None, what, self._free_wrists(q_start))
        period = self._grasp_yaw_period or 0.0
        return self._candidates(q_start, x, y, z, [yaw + k * period for k in range(self._grasp_yaw_count)], what, None)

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
                               straight_start=self.options.retreat_straight if self._near_table(q_start) else None)
        return self._finish(move, t0, "grip")

    def plan_place(self, q_start: np.ndarray, pad_color: str, obstacles: Sequence[Obstacle] | None = None,
                   carried: bool = True, xy: tuple[float, float] | None = None) -> Move:
        """Plan from a grasp ``q_start`` to the release pose above the place ``pad_color`` (a pad's colour, or the
        name of another of :attr:`places`).

        Lifts straight up, moves over a free slot of the pad (the one reached fastest, unless ``xy``
        [m] is given), descends straight and stops with the cube ``RELEASE_CLEARANCE`` above the pad.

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
            # the waist usually dominates a transfer: solve IK only for the slots it reaches soonest
            az = self.kin.azimuth_of(q_start)

            def by_waist(slots: list[tuple[float, float]]) -> list[tuple[float, float]]:
                return sorted(slots, key=lambda p: abs(_wrap(arm_azimuth(np.asarray(p), self.facts.azimuth_axis_xy) - az)))

            grid = [(pad.center[0] + dx, pad.center[1] + dy) for dx in K.PAD_SLOT_OFFSETS for dy in K.PAD_SLOT_OFFSETS]
            # a small box (a taught container): only the slots where the cube lies wholly on it (the centre always)
            grid = [g for g in grid if pad.contains(*g, margin=self.cell.cube.edge / 2)] or grid[:1]
            # a pad whose grid is full (many cubes of one colour) still has room between them: a denser grid then
            half = self.cell.cube.edge / 2 + K.DENSE_SLOT_INSET
            dense = [(float(x), float(y)) for x in np.arange(pad.x[0] + half, pad.x[1] - half + 1e-9, K.DENSE_SLOT_STEP)
                     for y in np.arange(pad.y[0] + half, pad.y[1] - half + 1e-9, K.DENSE_SLOT_STEP)]
            slot_sets = [by_waist(grid), by_waist(dense)]
        cands: list[_Candidate] = []
        for slots in slot_sets:
            n_free = 0
            for sx, sy in slots:
                if n_free >= K.PAD_SLOTS_SOLVED:
                    break
                if carried and self._slot_blocked(sx, sy, obstacles):
                    continue  # every goal there collides: no IK, no goal checks
                try:
                    got = self._candidates(q_start, sx, sy, self.z_release, None, f"{pad_color} pad at ({sx:.3f}, "
                                           f"{sy:.3f}) m", self._free_wrists(q_start))
                except UnreachableError:
                    continue
                # a slot counts once one of its goals is collision-free; the goals after that one are checked
                # only if the search is about to shape them (see _best_shaped), colliding ones before it are dropped
                for c in got:
                    c.free = None
                for i, c in enumerate(got):
                    if self._goal_free(c, scene):
                        n_free += 1
                        cands.extend(got[i:])
                        break
            if cands:
                break
        cands.sort(key=lambda c: c.lb)
        if not cands:
            raise UnreachableError(f"placing on the {pad_color} pad", "no free slot reachable inside the joint "
                                   "limits")
        T = self.kin.T_tool_to_base(q_start)
        lift = (T[0, 3], T[1, 3], T[2, 3]) if self.kin.points_down(T) else None
        if carried:  # see CARRY_WRIST_ACCEL_SCALE and SHAPING_JERK
            self._amax_plan, self._jerk_plan = self._amax_carry, self.options.jerk
        try:
            move = self._plan_best(f"place on {pad_color}", q_start, cands, scene, None, None, self.z_release,
                                   straight_end=self.options.release_straight,
                                   straight_start=self.options.lift_straight if lift is not None else None,
                                   group_wrists=True)
        finally:
            self._amax_plan, self._jerk_plan = self.amax, math.inf
        return self._finish(move, t0, "release")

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
        cand = _Candidate(q_goal, lower_bound(q_start, q_goal, self.vmax, self.amax), self.kin.yaw_of(Tg))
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

    # ------------------------------------------------------------------ candidates
    def _free_wrists(self, q_start: np.ndarray) -> list[float]:
        """Yaw-joint positions [rad] tried where any tool yaw will do: turns of ``PLACE_WRIST_TURNS`` from the
        start, wrapped into the joint's range."""
        lo, hi = self.kin.lower[self._yj], self.kin.upper[self._yj]
        out = []
        for d in K.PLACE_WRIST_TURNS:
            v = float(q_start[self._yj] + d)
            if v > hi + 1e-9 or v < lo - 1e-9:
                v = _wrap(v)
            out.append(v)
        return out

    def _candidates(self, q_start: np.ndarray, x: float, y: float, z: float, yaws: list[float] | None,
                    what: str, wrists: list[float] | None) -> list[_Candidate]:
        """Goal configurations for a top-down tool at (x, y, z): every IK branch x every yaw in ``yaws``
        (or, with ``yaws=None``, any yaw: the yaw joint set to each of ``wrists``), ranked by lower bound.

        One IK solution per branch (:meth:`_branch_solutions`); the yaw joint then gives every other tool yaw
        without another solve, in each of its turns that the joint's range allows (one more turn each way for a
        joint of more than a turn). A yaw joint of less than a full turn cannot reach every yaw from one
        solution: each requested yaw is then solved. Every goal is checked by forward kinematics.
        """
        yj, sign = self._yj, self.facts.yaw_sign
        lo, hi = self.kin.lower - 1e-9, self.kin.upper + 1e-9  # as kin.within_limits
        # the yaw joint turns one IK solution to every yaw when it spans a full turn; else each yaw is solved
        full_turn = hi[yj] - lo[yj] >= 2 * math.pi - 1e-6
        if yaws is None:
            targets = [arm_azimuth(np.array([x, y]), self.facts.azimuth_axis_xy)]
        else:
            targets = [yaws[0]] if full_turn else list(yaws)
        solved: list[tuple[float, np.ndarray]] = []
        for yaw0 in targets:
            try:
                solved += [(yaw0, q) for q in self._branch_solutions(self.kin.top_down(x, y, z, yaw0), q_start, what)]
            except UnreachableError:
                if len(targets) == 1:
                    raise
        if not solved:
            raise UnreachableError(what, "no inverse-kinematics branch inside the joint limits")
        blocks = []
        for yaw0, q in solved:
            if yaws is None:
                variants = list(wrists) if wrists is not None else [q[yj]]
            else:
                variants = [_wrap(q[yj] + sign * (yw - yaw0)) for yw in yaws]  # tool yaw + d <=> yaw joint + sign d
            if hi[yj] - lo[yj] > 2 * math.pi + 1e-6 and yaws is not None:  # the same tool yaws a turn away
                variants += [v + k * 2 * math.pi for v in variants for k in (-1, 1)]
            rows = np.repeat(q[None, :], len(variants), axis=0)
            rows[:, yj] = variants
            blocks.append(rows)
        qs = np.concatenate(blocks)
        qs = qs[np.all((qs >= lo) & (qs <= hi), axis=1)]
        qs = qs[_unique(qs)]
        # verify each goal by forward kinematics (cheap, and it catches a model or IK mistake)
        Ts = self.kin.tool_poses(qs)
        ok = ((np.linalg.norm(Ts[:, :3, 3] - (x, y, z), axis=1) < K.GOAL_POSITION_TOL)
              & (self.kin.down_components(Ts) < -1 + K.GOAL_DOWN_TOL))
        if yaws is not None:  # and at one of the yaws asked for (a derived branch's yaw joint is set by FK)
            got = self.kin.yaws_of(Ts)
            ok &= np.min(np.abs(np.angle(np.exp(1j * (got[:, None] - np.asarray(yaws)[None, :])))), axis=1) < 1e-4
        good, poses = qs[ok], Ts[ok]
        if not len(good):
            raise UnreachableError(what, "no inverse-kinematics branch inside the joint limits")
        lbs = lower_bound_many(q_start, good, self.vmax, self.amax)
        yaws_out = self.kin.yaws_of(poses).tolist()
        return [_Candidate(good[i], float(lbs[i]), yaws_out[i]) for i in np.argsort(lbs).tolist()]

    def _branch_solutions(self, T: np.ndarray, q_start: np.ndarray, what: str) -> list[np.ndarray]:
        """IK solutions of ``T``, one per branch: the one nearest the start first (:meth:`_ik`), then one per
        other branch: derived from it by the branch's kinematic identity where the robot has one
        (:class:`~wsort.robots.derived.BranchMap`, the yaw joint then set by forward kinematics), else solved
        from the branch's seed turned toward the target. Distinct in the joints other than the yaw joint."""
        kin, yj = self.kin, self._yj
        q0 = self._ik(T, q_start, what)
        out = [q0]
        keep = np.ones(len(q0), dtype=bool)
        keep[yj] = False
        br = kin.branches()
        turned = [kin.seed_for(T, seed, float(az)) for seed, az in zip(br.q, br.azimuths, strict=True)]
        if not turned:
            return out
        k0 = int(np.argmin([np.max(np.abs((q0 - t)[keep])) for t in turned]))  # the branch q0 is on
        m0 = br.maps[k0] if k0 < len(br.maps) else None
        base = q0 if k0 == 0 else (m0.invert(q0) if m0 is not None else None)  # its branch-0 twin
        yaw0 = kin.yaw_of(T)
        for k, seed in enumerate(turned):
            if k == k0:
                continue
            mk = br.maps[k] if k < len(br.maps) else None
            if base is not None and (k == 0 or mk is not None):
                qk = base.copy() if k == 0 else mk.apply(base)  # type: ignore[union-attr]
                qk[yj] = q0[yj]
                qk[yj] += self.facts.yaw_sign * _wrap(yaw0 - kin.yaw_of(kin.T_tool_to_base(qk)))
            else:
                sol = kin.solve(T, seed, K.IK_BRANCH_ITERATIONS)
                if sol is None:
                    continue
                qk = sol.q
            if all(np.max(np.abs((qk - q)[keep])) > K.BRANCH_DISTINCT for q in out):
                out.append(qk)
        return out

    def _ik(self, T: np.ndarray, q_near: np.ndarray, what: str) -> np.ndarray:
        """IK from a few good seeds first (the start with its azimuth joint turned to the target, the first
        branch seed), then from the robot's full seed set."""
        x, y = float(T[0, 3]), float(T[1, 3])
        br = self.kin.branches()
        seeds = [self.kin.turned_toward(np.asarray(q_near, dtype=float), x, y)]
        if len(br.q):
            seeds.append(self.kin.turned_toward(br.q[0], x, y, float(br.azimuths[0])))
        for s in seeds[:K.IK_FAST_SEEDS]:
            sol = self.kin.solve(T, s)
            if sol is not None:
                return sol.q
        return self.kin.ik(T, q_near, target=what)

    def _above(self, q: np.ndarray, height: float) -> np.ndarray:
        """The configuration with the tool ``height`` [m] straight above its pose at ``q`` (seeded by q)."""
        T = self.kin.T_tool_to_base(q)
        T[2, 3] += height
        sol = self.kin.solve(T, q)
        if sol is None:
            sol_q = self.kin.ik(T, q, target=f"point {height:.3f} m above ({T[0, 3]:.3f}, {T[1, 3]:.3f})")
            return sol_q
        return sol.q

    # ------------------------------------------------------------------ routes and the search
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

    def _waypoints(self, q_start: np.ndarray, cand: _Candidate, straight_start: float | None,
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

    def _plan_best(self, name: str, q_start: np.ndarray, cands: list[_Candidate], scene: CollisionScene,
                   x: float | None, y: float | None, z: float, straight_end: float | None,
                   straight_start: float | None, group_wrists: bool = False) -> Move:
        """The fastest collision-free move to one of ``cands`` (ranked by lower bound).

        The shaped search first; when it finds nothing within ``SHAPED_CHECKS``, the blended polyline routes
        (longer straight parts, up-over-down detours) and RRT-Connect (:meth:`_plan_best_blended`).
        """
        contacts: list[str] = []
        skipped: list[str] = []
        if not self.options.stop_at_waypoints:
            found = self._best_shaped(q_start, cands, scene, straight_start, straight_end, contacts, skipped,
                                      group_wrists)
            if found is not None:
                cand, plan = found
                return self._move(name, q_start, cand, plan, len(cands))
            logger.debug("%s: no free shaped path in %d checks; blended routes next", name, K.SHAPED_CHECKS)
        return self._plan_best_blended(name, q_start, cands, scene, straight_end, straight_start, contacts,
                                       skipped)

    def _best_shaped(self, q_start: np.ndarray, cands: list[_Candidate], scene: CollisionScene,
                     straight_start: float | None, straight_end: float | None, contacts: list[str],
                     skipped: list[str], group_wrists: bool = False) -> tuple[_Candidate, _Plan] | None:
        """Best-first search over (candidate, route): the collision-free shaped path of least design time.

        Every candidate starts on the direct route (the default straight parts, the transfer at least
        ``clear_height`` high in its middle). When its path collides, the route is changed where the contact
        was: near the start (the first ``ROUTE_END_SHARE`` of the path) the start's straight part gets longer,
        near the goal the goal's, in between the transfer goes higher (``STRAIGHT_HEIGHTS``,
        ``transfer_heights``); a candidate that has run out of changes is dropped. A (candidate, route) is
        shaped (IK of its vertical parts, ruckig) only while the candidate's lower bound is below the least
        design time shaped but not yet checked (it could not be faster otherwise); shaped ones are
        collision-checked in order of design time. So no candidate is given up for a slower one, yet
        usually one or two are shaped and only the winner is timed by TOPP-RA.

        Shortcuts: a contact inside the start's own vertical part rules out that start height for every
        candidate; with ``group_wrists`` (a place), the wrist turns of one slot and branch are a family that
        shares one shape's verdict per route; a changed route is first probed where its parent collided; a
        goal not checked yet is checked only when it is about to be shaped (a colliding goal is never shaped,
        and the entries it leaves in the queue until then change no other candidate's turn).
        The search gives up after ``SHAPED_CHECKS`` collision checks or ``SHAPED_SHAPES`` shapes.
        """
        starts: dict[float, VerticalPart] = {}  # the start's vertical part per height, shared by candidates
        seq = itertools.count()
        first = _Route(straight_start, straight_end, self.options.clear_height)
        waiting = [(c.lb, next(seq), i, first) for i, c in enumerate(cands)]  # (lower bound, tie, cand, route)
        heapq.heapify(waiting)
        seen: set[tuple[int, _Route]] = set()
        shaped: list[tuple[float, float, int, int, _Route, ShapedPath]] = []  # (time, wrist turn, tie, cand, ..)
        # a place's wrist turns of one slot and branch are one family (see the rules below); a grasp's yaws are
        # not: their wrist turns decide the move's time and where the fingers go beside the cube
        families = ([tuple(row) for row in np.round(np.array([np.delete(c.q_goal, self._yj) for c in cands]), 6).tolist()]
                    if group_wrists and cands else [(float(i),) for i in range(len(cands))])
        collided: dict[tuple[tuple[float, ...], _Route], tuple[float, float]] = {}  # family -> (where, design time)
        pending: dict[tuple[tuple[float, ...], _Route], float] = {}  # design time of a family's first shape
        hints: dict[tuple[int, _Route], float] = {}  # where (fraction of the path) the route it changes collided
        checks = shapes = 0
        bad_starts: set[float | None] = set()  # start heights whose own vertical part collides (for every goal)
        while (waiting or shaped) and checks < K.SHAPED_CHECKS and shapes < K.SHAPED_SHAPES:
            if waiting and (not shaped or waiting[0][0] < shaped[0][0]):
                key, _t, i, route = heapq.heappop(waiting)
                if route.start in bad_starts:
                    continue
                family = (families[i], route)
                if family in collided:  # a sibling collided on this route: go on to its changed routes
                    where, dur = collided[family]
                    self._push_successors(i, route, where, max(dur, key), waiting, seen, seq, hints)
                    continue
                if family in pending and pending[family] > key:  # a sibling is shaped and not yet checked: its
                    # time is this one's too when the wrist does not limit the move, so wait for its verdict
                    heapq.heappush(waiting, (pending[family], next(seq), i, route))
                    continue
                if not self._goal_free(cands[i], scene):  # (checked only now: see the docstring)
                    continue
                shapes += 1
                try:
                    path = self._shape(q_start, cands[i], route, starts)
                except (PlanningError, UnreachableError) as exc:
                    skipped.append(f"{route.name}: {exc}")
                    continue
                pending.setdefault(family, round(path.duration, 6))
                # equal times (a wrist turn that does not limit the move): the least turn, not rounding noise
                heapq.heappush(shaped, (round(path.duration, 6), _wrist_turn(cands[i], q_start, self._yj), next(seq), i,
                                        route, path))
                continue
            _dur, _sq, _t, i, route, path = heapq.heappop(shaped)
            if route.start in bad_starts:
                continue
            family = (families[i], route)
            if family in collided:  # a sibling (same slot and branch, another wrist turn) collided on this route:
                where, dur = collided[family]  # it very likely does too; go on to its changed routes
                self._push_successors(i, route, where, max(dur, path.duration), waiting, seen, seq, hints)
                continue
            checks += 1
            h = hints.get((i, route))
            probe = [] if h is None else [path.length * (h + d) for d in K.HINT_OFFSETS]
            check = scene.check_path(path, path.length, hints=probe)
            if not check.free:
                contacts.append(f"{route.name}: {check.contact}")
                if path.start is not None and check.s <= path.start.duration:
                    bad_starts.add(route.start)  # the start's vertical part is the same for every candidate
                collided[family] = (check.s / path.length, path.duration)
                self._push_successors(i, route, check.s / path.length, path.duration, waiting, seen, seq, hints)
                continue
            try:
                self._check_vertical_shaped(path)
            except PlanningError as exc:
                skipped.append(f"{route.name}: {exc}")
                continue
            timing: Timing = "toppra"
            try:
                traj = time_geometric_path(path, self.vmax, self._amax_plan, self.rate_hz)
            except PlanningError as exc:  # the design is a timing too: use it, checked like TOPP-RA's
                logger.debug("TOPP-RA failed on a shaped path (%s); timed by its design", exc)
                traj = path.design_trajectory(self.rate_hz)
                report = check_limits(traj, self.vmax, self._amax_plan)
                if not report.ok:
                    skipped.append(f"{route.name}: design timing off the limits ({report})")
                    continue
                timing = "design"
            return cands[i], _Plan(path.key_configurations(), (), path, traj, route.name, timing)
        return None

    def _push_successors(self, i: int, route: _Route, where: float, duration: float,
                         waiting: list[tuple[float, int, int, _Route]], seen: set[tuple[int, _Route]],
                         seq: itertools.count, hints: dict[tuple[int, _Route], float]) -> None:
        """Queue candidate ``i`` on the routes that change ``route`` where it collided (``where``: fraction of
        the path), each with that fraction as a hint to probe first (a changed route often collides where
        the one it changes did). A changed route is rarely faster than the one it changes, so it is ranked
        by that one's ``duration``."""
        part = "start" if where < K.ROUTE_END_SHARE else "end" if where > 1 - K.ROUTE_END_SHARE else "middle"
        for nxt in route.successors(part, self.options.transfer_heights):
            hints.setdefault((i, nxt), where)
            if (i, nxt) not in seen:
                seen.add((i, nxt))
                heapq.heappush(waiting, (duration, next(seq), i, nxt))

    def _shape(self, q_start: np.ndarray, cand: _Candidate, route: _Route, starts: dict[float, VerticalPart]
               ) -> ShapedPath:
        """The shaped path (see :mod:`wsort.motion.shaping`) from ``q_start`` to ``cand`` on ``route``: its
        vertical parts, a ruckig transfer between their tops, raised through a via state (at the route's
        fraction of the transfer's time) where the tool would be lower than the route's transfer height."""
        start = end = None
        via_z = route.transfer_z
        if route.start is not None:
            hs = round(route.start, 6)
            if hs not in starts:
                starts[hs] = self._vertical(q_start, hs)
            start = starts[hs]
        if route.end is not None:
            end = self._vertical(cand.q_goal, round(route.end, 6))
        zero = np.zeros_like(q_start)
        p0, v0, a0 = (start.q_top, start.qd_top, start.qdd_top) if start is not None else (q_start, zero, zero)
        p1, v1, a1 = (end.q_top, -end.qd_top, end.qdd_top) if end is not None else (cand.q_goal, zero, zero)
        jerk = self._jerk_plan
        seg = ruckig_segment(p0, v0, p1, v1, self.vmax, self._amax_plan, jerk, a0, a1)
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

    def _vertical(self, q_stop: np.ndarray, height: float) -> VerticalPart:
        """The straight vertical part of ``height`` [m] above the stop ``q_stop`` (IK at its middle and top)."""
        q_mid, q_top = self._above_cached(q_stop, height / 2), self._above_cached(q_stop, height)
        return vertical_part(q_stop, q_mid, q_top, height, self.vmax, self._amax_plan)

    def _above_cached(self, q: np.ndarray, height: float) -> np.ndarray:
        """:meth:`_above`, remembered. The yaw joint turns the tool about its vertical approach axis, so
        configurations differing only in it share one IK solve: the cache is keyed by the other joints and
        the result carries the yaw joint's offset."""
        yj = self._yj
        key = (tuple(np.round(np.delete(q, yj), 10).tolist()), round(height, 6))
        hit = self._above_memo.get(key)
        if hit is None:
            hit = self._above(q, height).copy()
            hit[yj] -= q[yj]  # stored relative to the yaw joint of the stop
            if len(self._above_memo) >= K.ABOVE_CACHE_SIZE:
                self._above_memo.pop(next(iter(self._above_memo)))
            self._above_memo[key] = hit
        out = hit.copy()
        out[yj] += q[yj]
        return out

    def _check_vertical_shaped(self, path: ShapedPath) -> None:
        """Every point of each vertical part lies within VERTICAL_TOL of the vertical line through its stop
        (``VERTICAL_CHECK_POINTS`` per part, the stop first; the path and FK evaluated at all of them at once)."""
        intervals = path.vertical_intervals
        if not intervals:
            return
        n = K.VERTICAL_CHECK_POINTS
        ps = self.kin.tool_positions(path(np.concatenate([np.linspace(a, b, n) for a, b in intervals])))
        for part in ps.reshape(len(intervals), n, 3):
            p_stop = part[0]
            for p in part[1:]:
                dev = math.hypot(p[0] - p_stop[0], p[1] - p_stop[1])
                if dev > K.VERTICAL_TOL:
                    raise PlanningError(f"vertical part deviates {dev * 1e3:.2f} mm from its line at "
                                        f"{(p[2] - p_stop[2]) * 1e3:.1f} mm above the stop")

    def _plan_best_blended(self, name: str, q_start: np.ndarray, cands: list[_Candidate], scene: CollisionScene,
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
            timed: list[tuple[float, _Candidate, _Plan]] = []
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
        first = next((c for c in cands if self._goal_free(c, scene)), None)
        if self.options.rrt and first is not None:
            plan_rrt = self._rrt(q_start, first, scene, straight_start, straight_end)
            if plan_rrt is not None:
                return self._move(name, q_start, first, plan_rrt, len(cands))
            contacts.append("rrt: no path")
        why = "; ".join((contacts + skipped)[:6])
        raise PlanningError(f"{name}: no collision-free path ({why})")

    @staticmethod
    def _goal_free(cand: _Candidate, scene: CollisionScene) -> bool:
        """Whether the candidate's goal configuration is collision-free (checked once, when first needed)."""
        if cand.free is None:
            cand.free = not scene.in_collision(cand.q_goal)
        return cand.free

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

    def _time(self, W: np.ndarray, blends: list[float], path: BlendedPath, Wm: np.ndarray, route: str) -> _Plan:
        """Time the path built by :meth:`_path` (``W``: the unmerged waypoints)."""
        if Wm.shape[0] < 2:
            traj = Trajectory.hold(W[-1])
        elif self.options.stop_at_waypoints:
            traj = rest_to_rest(Wm, self.vmax, self._amax_plan, self.rate_hz)
        else:
            traj = time_geometric_path(path, self.vmax, self._amax_plan, self.rate_hz)
        return _Plan(W, tuple(blends), path, traj, route)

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

    def _rrt(self, q_start: np.ndarray, cand: _Candidate, scene: CollisionScene, straight_start: float | None,
             straight_end: float | None) -> _Plan | None:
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

    # ------------------------------------------------------------------ results
    def _move(self, name: str, q_start: np.ndarray, cand: _Candidate, plan: _Plan, n_cands: int) -> Move:
        T = self.kin.T_tool_to_base(cand.q_goal)
        return Move(name=name, trajectory=plan.trajectory, duration_s=plan.trajectory.duration,
                    lower_bound_s=lower_bound(q_start, cand.q_goal, self.vmax, self.amax), planning_time_s=0.0,
                    waypoints=plan.waypoints, tool_target=(float(T[0, 3]), float(T[1, 3]), float(T[2, 3]),
                                                           self.kin.yaw_of(T)),
                    route=plan.route, candidates=n_cands,
                    timing="rest-to-rest" if self.options.stop_at_waypoints else plan.timing)

    def _finish(self, move: Move, t0: float, action: ToolAction | None) -> Move:
        return dataclasses.replace(move, planning_time_s=time.perf_counter() - t0, tool_after=action,
                                   tool_s=self.cell.tool.actuation_time if action else 0.0)


# ---------------------------------------------------------------------------- helpers


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _wrist_turn(cand: _Candidate, q_start: np.ndarray, yaw_joint: int) -> float:
    """|yaw joint turn| [rad] of a candidate from the start: among equally fast moves the least turn wins."""
    return abs(_wrap(float(cand.q_goal[yaw_joint] - q_start[yaw_joint])))


def _unique(qs: np.ndarray) -> list[int]:
    """Indices of the configurations ``qs`` (shape (K, n)) kept when every one within 1e-6 rad (max-norm)
    of an earlier kept one is dropped."""
    near = np.max(np.abs(qs[:, None, :] - qs[None, :, :]), axis=2) <= 1e-6  # (i, j): q_i close to q_j
    if not np.tril(near, -1).any():  # (the usual case) none is close to an earlier one: all are kept
        return list(range(len(qs)))
    kept: list[int] = []
    for i in range(len(qs)):
        if not near[i, kept].any():
            kept.append(i)
    return kept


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


__all__ = ["Move", "MotionPlanner", "PlannerOptions"]
