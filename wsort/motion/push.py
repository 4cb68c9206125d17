"""Pushing a cube over the table with the tool: the moves of a singulation push.

A push moves one cube a short way along one of its face normals ``d`` (the push direction, angle ``phi`` in
the table plane). It is two moves, each between two stops of the arm:

* **approach**: from where the arm is to the pre-push pose, a top-down tool pose low beside the cube, ending
  in a straight vertical descent (:meth:`MotionPlanner.plan_descent`). The pusher's contact face then stands
  ``PUSH_STANDOFF`` behind the cube's rear face (the face opposite ``d``). The cube is part of this move's
  collision scene (the whole arm, fingers included, must clear it);
* **stroke**: a straight horizontal line of the tool at the same height and yaw, ``PUSH_STANDOFF + distance``
  long along ``d``: IK waypoints every ``PUSH_STEP`` joined by small blends, checked by forward kinematics to
  stay within ``PUSH_LINE_TOL`` of the line, collision-checked against everything but the pushed cube (which
  moves with the pusher: where it sweeps is the caller's check, :mod:`wsort.sort.singulate`), and timed by
  TOPP-RA at the same joint speed limits as every other move and ``PUSH_ACCEL_SCALE`` of the acceleration
  limits (the contact shakes the wrist).

The pusher, per tool (:func:`pusher_of`):

* a two-finger gripper pushes with the inner face of one **open** finger: the tool's closing axis lies along
  ``d`` and the cube is between the open fingers, the trailing finger's pad on its rear face. The fingers
  stay open (no actuation, no stop for the tool), so the planner's collision model (fingers locked open) is
  the tool as it is. The tool frame is then ``open_gap / 2`` ahead of the contact face, at the grasp height
  (the pad spans the cube's face from 3.5 mm above the table up: a flat pusher over the whole face does not
  tip the cube);
* a suction cup does not push (:func:`pusher_of` gives ``None``; the loop then skips cubes that stay blocked,
  as before). Its side would have to touch the cube's face below the height at which a push tips the cube
  (``edge / (2 mu)``, ~8 mm for a 2 cm cube at the friction of 1.2), but the iiwa14's cup is 12 mm tall on a
  40 mm stem: with the cup's rim that low, the stem reaches below the cube's top and lands on it. Pushing with
  the side of a cup whose stem clears the cube needs the cup's rim 11 mm or more above the table, and then it
  pushes above the centre of mass.

After the stroke the pusher rests on the cube's face; the move that leaves (to the capture pose, for a
re-detection) models the cube there by :func:`pushed_obstacle`, shrunk, between the fingers.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from wsort.errors import PlanningError
from wsort.motion import constants as K
from wsort.motion.collision import CollisionScene, Obstacle, cube_obstacle
from wsort.motion.limits import lower_bound
from wsort.motion.path import BlendedPath, merge_waypoints
from wsort.motion.planner import MotionPlanner, Move
from wsort.motion.timing import time_geometric_path
from wsort.tools import TwoFingerGripper

PUSH_STANDOFF = 0.003  # [m] pusher face to the cube's rear face at the pre-push pose (the descent must not touch it)
PUSH_STEP = 0.004  # [m] tool travel between IK waypoints of a stroke (a joint-space line bows off the Cartesian one)
PUSH_LINE_TOL = 0.001  # [m] largest deviation of the tool from the stroke's straight line (checked by FK)
PUSH_CHECK_POINTS = 40  # FK samples of a stroke when checking that it is straight
PUSH_ACCEL_SCALE = 0.5  # share of the acceleration limits a stroke is timed with: the finger-cube contact shakes the
# position-controlled wrist (as while carrying, CARRY_WRIST_ACCEL_SCALE); timed at the limits, the measured wrist
# rotation reached 1.2x its acceleration limit during an L scene's push. A gentler stroke also leaves the cube
# where it was planned to go (it slides on less after the pusher stops)
PUSHED_SHRINK = 0.002  # [m] per side: the pushed cube as the move leaving it models it (a finger rests on its face)


@dataclass(frozen=True)
class Pusher:
    """How a tool pushes (see the module docstring).

    Attributes:
        offset: Distance [m] from the contact face to the tool frame along the push direction (positive: the
            tool frame is ahead of the face, over the cube).
        height: Tool frame above the table top while pushing [m].
        yaw_turns: Tool yaws [rad] that push the same, relative to the yaw whose reference axis (the closing
            axis of a gripper) points along the push (a yaw is the reference axis's angle from the cell's +y,
            so that yaw is the push direction less 90 deg): 0 and pi, either finger may trail.
        kind: What pushes, for messages (``"open finger"``).
    """

    offset: float
    height: float
    yaw_turns: tuple[float, ...]
    kind: str


@dataclass(frozen=True)
class PushMoves:
    """A planned push.

    Attributes:
        approach: To the pre-push pose (ends at rest, tool low beside the cube).
        stroke: The straight push (ends at rest, the pusher on the cube's face).
        cube_from: The cube's centre before the push (x, y) [m], as detected.
        cube_to: Where the stroke leaves it (x, y) [m] (planned).
        direction: Push direction in the table plane [rad].
        distance: Planned travel of the cube [m].
    """

    approach: Move
    stroke: Move
    cube_from: tuple[float, float]
    cube_to: tuple[float, float]
    direction: float
    distance: float

    @property
    def duration_s(self) -> float:
        return self.approach.duration_s + self.stroke.duration_s


def pusher_of(planner: MotionPlanner) -> Pusher | None:
    """The pusher of the planner's tool, or ``None`` for a tool that does not push (see the module docstring)."""
    tool = planner.cell.tool
    if isinstance(tool, TwoFingerGripper):
        return Pusher(tool.open_gap / 2, planner.z_grasp, (0.0, math.pi), "open finger")
    return None


def pushed_obstacle(planner: MotionPlanner, xy: tuple[float, float], yaw: float) -> Obstacle:
    """The cube at the end of a stroke, shrunk by ``PUSHED_SHRINK`` per side (the pusher rests on its face)."""
    return cube_obstacle("pushed cube", xy[0], xy[1], yaw, planner.cell.cube.edge, -PUSHED_SHRINK)


def tool_line(pusher: Pusher, edge: float, xy: tuple[float, float], direction: float, distance: float,
              lateral: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The tool's (x, y) [m] at the start and the end of a stroke that moves a cube of ``edge`` [m] centred at
    ``xy`` by ``distance`` [m] along ``direction`` [rad], the pusher ``lateral`` [m] off the face's middle
    (to the left of ``d``)."""
    d = np.array([math.cos(direction), math.sin(direction)])
    n = np.array([-d[1], d[0]])
    start = np.asarray(xy, dtype=float) + d * (pusher.offset - edge / 2 - PUSH_STANDOFF) + n * lateral
    return start, start + d * (PUSH_STANDOFF + distance)


def plan_push(planner: MotionPlanner, q_start: np.ndarray, xy: tuple[float, float], yaw: float, direction: float,
              distance: float, approach_obstacles: list[Obstacle], stroke_obstacles: list[Obstacle],
              lateral: float = 0.0, between: Obstacle | None = None) -> PushMoves:
    """Plan the push of the cube at ``xy`` [m] (yaw ``yaw`` [rad]) by ``distance`` [m] along ``direction`` [rad].

    Args:
        q_start: Where the arm is [rad].
        approach_obstacles: What the approach must clear, the pushed cube not included (it is added here).
        stroke_obstacles: What the stroke must clear (never the pushed cube).
        lateral: The pusher's offset [m] along the face from its middle (to the left of the push direction).
        between: An object between the open fingers at the start (a cube just pushed), or ``None``.

    Raises:
        UnreachableError: No IK for the pre-push pose.
        PlanningError: The tool does not push; no collision-free approach; a stroke that cannot be kept straight
            or collides.
    """
    pusher = pusher_of(planner)
    if pusher is None:
        raise PlanningError(f"a {planner.cell.tool.kind} tool does not push")
    edge = planner.cell.cube.edge
    (x0, y0), (x1, y1) = tool_line(pusher, edge, xy, direction, distance, lateral)
    cube = cube_obstacle("cube to push", xy[0], xy[1], yaw, edge, -K.TARGET_SHRINK)
    obstacles = list(approach_obstacles)
    if between is not None:
        obstacles.append(between)
    approach = planner.plan_descent(q_start, float(x0), float(y0), pusher.height,
                                    [direction - math.pi / 2 + t for t in pusher.yaw_turns], obstacles, target=cube,
                                    name=f"push approach ({xy[0]:.3f}, {xy[1]:.3f})")
    stroke = plan_stroke(planner, approach.trajectory.end, float(x1), float(y1), stroke_obstacles,
                         name=f"push ({xy[0]:.3f}, {xy[1]:.3f}) {1000 * distance:.0f} mm at "
                              f"{math.degrees(direction):.0f} deg")
    d = (math.cos(direction), math.sin(direction))
    to = (xy[0] + d[0] * distance, xy[1] + d[1] * distance)
    return PushMoves(approach, stroke, (float(xy[0]), float(xy[1])), (float(to[0]), float(to[1])), direction, distance)


def plan_stroke(planner: MotionPlanner, q_start: np.ndarray, x: float, y: float, obstacles: list[Obstacle],
                name: str = "stroke") -> Move:
    """A straight horizontal move of the tool from its pose at ``q_start`` to (x, y) [m], height and yaw kept.

    Raises:
        PlanningError: No IK along the line, the path leaves the line by more than ``PUSH_LINE_TOL``, or it
            collides with ``obstacles``.
    """
    t0 = time.perf_counter()
    kin = planner.kin
    q_start = np.asarray(q_start, dtype=float)
    T0 = kin.T_tool_to_base(q_start)
    p0 = T0[:3, 3].copy()
    length = math.hypot(x - p0[0], y - p0[1])
    pieces = max(2, math.ceil(length / PUSH_STEP))
    W = [q_start]
    for k in range(1, pieces + 1):
        T = T0.copy()
        T[0, 3], T[1, 3] = p0[0] + (x - p0[0]) * k / pieces, p0[1] + (y - p0[1]) * k / pieces
        sol = kin.solve(T, W[-1])
        if sol is None:
            raise PlanningError(f"{name}: no IK {1000 * length * k / pieces:.0f} mm along the stroke")
        W.append(sol.q)
    Wm, blends = merge_waypoints(np.array(W), [K.VERTICAL_BLEND] * (len(W) - 2))
    path = BlendedPath(Wm, blends)
    p1 = kin.T_tool_to_base(Wm[-1])[:3, 3]
    ss = np.linspace(0.0, path.length, PUSH_CHECK_POINTS)
    for p in kin.tool_positions(path(ss)):  # distance from the segment p0 -> p1
        u = np.clip(np.dot(p - p0, p1 - p0) / max(float(np.dot(p1 - p0, p1 - p0)), 1e-12), 0.0, 1.0)
        dev = float(np.linalg.norm(p - (p0 + u * (p1 - p0))))
        if dev > PUSH_LINE_TOL:
            raise PlanningError(f"{name}: the tool leaves the stroke's line by {1000 * dev:.2f} mm")
    check = CollisionScene(planner.arm, obstacles).check_path(path, path.length)
    if not check.free:
        raise PlanningError(f"{name}: {check.contact}")
    traj = time_geometric_path(path, planner.vmax, PUSH_ACCEL_SCALE * planner.amax, planner.rate_hz)
    T1 = kin.T_tool_to_base(Wm[-1])
    return Move(name=name, trajectory=traj, duration_s=traj.duration,
                lower_bound_s=lower_bound(q_start, Wm[-1], planner.vmax, planner.amax),
                planning_time_s=time.perf_counter() - t0, waypoints=Wm,
                tool_target=(float(T1[0, 3]), float(T1[1, 3]), float(T1[2, 3]), kin.yaw_of(T1)), route="stroke")


__all__ = ["PUSHED_SHRINK", "PUSH_STANDOFF", "PushMoves", "Pusher", "plan_push", "plan_stroke", "pushed_obstacle",
           "pusher_of", "tool_line"]
