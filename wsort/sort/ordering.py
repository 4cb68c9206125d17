"""The pick order of the sorting loop: the order of the task's best lower bound from where the arm is."""

from __future__ import annotations

import math

import numpy as np

from wsort.errors import UnreachableError
from wsort.motion.best_bound import BoundSolver, Target
from wsort.motion.planner import MotionPlanner
from wsort.sort.outcome import xy_of
from wsort.sort.placing import Placing, shape_of
from wsort.vision import Detection


def best_order(planner: MotionPlanner, bounds: BoundSolver, placing: Placing, q: np.ndarray,
               dets: list[Detection]) -> list[Detection]:
    """The pick order of the task's best lower bound from ``q`` (:mod:`wsort.motion.best_bound`, every order up
    to its ``MAX_EXACT`` objects): the order the bound the run is scored against would take, over the grasps,
    places and release yaws the planner can use. Objects no grasp reaches, or without a place, go last (their
    pick reports why)."""
    idx, targets = [], []
    for i, d in enumerate(dets):
        place = placing.target(d.color, shape_of(d))
        if place is None:
            continue
        x, y = xy_of(d)
        try:
            planner.grasp_goals(q, x, y, None, math.radians(d.yaw_deg))
        except UnreachableError:
            continue
        idx.append(i)
        targets.append(Target(x, y, math.radians(d.yaw_deg), place))
    order: tuple[int, ...] = ()
    if targets:
        try:
            order = bounds.best(q, targets).order
        except UnreachableError:  # a place out of reach: keep the detection order, the place reports it
            order = tuple(range(len(targets)))
    first = [dets[idx[k]] for k in order]
    return first + [d for d in dets if not any(d is f for f in first)]
