"""What motion planning is made of: the planner's options, a planned move, and the search's records.

:class:`PlannerOptions` and :class:`Move` are the public types of :mod:`wsort.motion.planner` (which
re-exports them); :class:`GoalCandidate` and :class:`PathPlan` are what the planner's searches pass
between them: a goal configuration with its lower bound, and a timed path to it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from wsort.motion import constants as K
from wsort.motion.path import BlendedPath
from wsort.motion.shaping import ShapedPath
from wsort.motion.trajectory import Trajectory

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
        clear_height: Least tool height [m] at the middle of a shaped transfer's first route, open fingers (over
            the table's cubes; a route that meets one is raised).
        carry_clear_height: The same while carrying a cube [m].
        jerk: Jerk limit of the shaping profiles while carrying a cube [rad/s^3] (``math.inf``: accelerations
            change in steps, as in every move without a cube).
        blend_height: Vertical travel above a straight part in which a corner blend may turn [m].
        grasp_height: Tool frame above the table top at a grasp [m] (``None``: the object's height less the
            tool's ``grasp_depth``).
        inflation: Margin by which :meth:`MotionPlanner.obstacles` inflates cubes [m].
        transfer_heights: Tool heights [m] of the up-over-down detours, tried in turn.
        candidates_timed: Grasp / place candidates fully timed per attempt.
        rrt: Whether to fall back to RRT-Connect when every detour collides.
        straight_lean: How far the straight parts of open fingers lean from the vertical toward where the arm
            goes, in any direction [m per m of height] (0: vertical): a suction cup's retreat from a released
            object (a two-finger gripper's leans along the faces, by ``approach_lean``); push and free moves are
            always vertical.
        carry_straight_lean: The same for a place's straight parts, carrying a cube (its lift and its descent
            onto the pad) [m per m].
        approach_lean: The same for a two-finger pick's descent onto the object and its retreat from a released
            one, only along the fingers' faces (square to the closing axis: they slide past the object's faces,
            never toward them) [m per m] (0: the gripper's pick leans as a suction cup's does; a suction cup's
            descent stays vertical).
    """

    velocity_scale: float = 1.0
    acceleration_scale: float = 1.0
    stop_at_waypoints: bool = False
    approach_straight: float = K.APPROACH_STRAIGHT_MIN
    lift_straight: float = K.LIFT_STRAIGHT
    release_straight: float = K.RELEASE_STRAIGHT
    retreat_straight: float = K.RETREAT_STRAIGHT
    clear_height: float = K.CLEAR_HEIGHT
    carry_clear_height: float = K.CARRY_CLEAR_HEIGHT
    jerk: float = K.SHAPING_JERK
    blend_height: float = K.BLEND_HEIGHT
    grasp_height: float | None = None
    inflation: float = K.CUBE_INFLATION
    transfer_heights: tuple[float, ...] = K.TRANSFER_HEIGHTS
    candidates_timed: int = K.CANDIDATES_TIMED
    rrt: bool = True
    straight_lean: float = K.STRAIGHT_SLANT
    carry_straight_lean: float = K.CARRY_STRAIGHT_SLANT
    approach_lean: float = K.APPROACH_SLANT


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
class GoalCandidate:
    q_goal: np.ndarray
    lb: float
    yaw: float
    # False: the goal configuration collides; None: a place goal not checked yet (checked when the search
    # is about to shape it); True: checked free, or not filtered (a grasp's goal is checked with its path)
    free: bool | None = True
    after: float = 0.0  # [s] a lower bound of the move after this one from this goal (0: not considered)


@dataclass(frozen=True)
class PathPlan:
    waypoints: np.ndarray
    blends: tuple[float, ...]
    path: BlendedPath | ShapedPath
    trajectory: Trajectory
    route: str
    timing: Timing = "toppra"



def wrap_angle(a: float) -> float:
    """``a`` [rad] wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi
