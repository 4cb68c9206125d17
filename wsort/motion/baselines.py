"""The planners compared in ``wsort sort --planner`` and ``wsort bench``: wsort's and two baselines."""

from __future__ import annotations

from typing import TYPE_CHECKING

from wsort.errors import InputError

if TYPE_CHECKING:  # the planner (pinocchio, toppra) is imported only when options are made
    from wsort.motion.planner import PlannerOptions

MOVEIT_DEFAULT_SCALING = 0.1  # MoveIt's default velocity and acceleration scaling factors

PLANNERS = ("wsort", "stop-and-go", "moveit-defaults")  # the order of every table
"""``wsort``: shaped, time-optimal paths (ruckig profiles timed by TOPP-RA). ``stop-and-go``: the key
waypoints (above the cube, the vertical parts, the transfer), every segment timed rest to rest at full limits
(a straightforward MoveIt-style script). ``moveit-defaults``: the same with velocity and acceleration scaled
by 0.1 (what a new MoveIt user gets)."""


def planner_options(name: str) -> PlannerOptions:
    """The :class:`PlannerOptions` of a named planner.

    Raises:
        InputError: An unknown name (the valid ones are listed).
    """
    from wsort.motion.planner import PlannerOptions

    if name == "wsort":
        return PlannerOptions()
    if name == "stop-and-go":
        return PlannerOptions(stop_at_waypoints=True)
    if name == "moveit-defaults":
        return PlannerOptions(stop_at_waypoints=True, velocity_scale=MOVEIT_DEFAULT_SCALING,
                              acceleration_scale=MOVEIT_DEFAULT_SCALING)
    raise InputError(f"--planner: {name!r} is not one of: {', '.join(PLANNERS)}")
