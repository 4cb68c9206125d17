"""The best lower bound of a run's task, for scoring (:mod:`wsort.motion.best_bound` on the scenario's ground
truth, with the run's own pushes and viewing poses), and the rule that makes it the headline's denominator."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from wsort.config import Cell


def best_of(search_s: float, own_stops_s: float, all_sorted: bool) -> float:
    """The task's best lower bound [s]: the search's (:func:`task_best_bound`), or the bound of the run's own stops
    where that is lower and the run sorted everything (its stops are then a chain of the same task).

    The search samples what it cannot enumerate: a redundant arm's (more than six joints) self-motion at its IK
    branches alone, the pad on a grid. A run's IK starts from where the arm is and can land between those
    samples (the iiwa's random 13: 3.301 s of its own stops against 3.336 s): the task's least bound is then at
    most the run's own, and the headline ratio must not be taken over a higher one. This only lowers the
    bound, so it never flatters a run."""
    if all_sorted and own_stops_s > 0 and math.isfinite(search_s):
        return min(search_s, own_stops_s)
    return search_s


def task_best_bound(cell: Cell, scenario: Any, seed: int, cubes: int | None, q_capture: np.ndarray,
                    placing: Any = None, q_views: np.ndarray | None = None,
                    pushes: Sequence[tuple[np.ndarray, tuple[float, float], tuple[float, float], float]] = ()) -> float:
    """The best lower bound [s] of a scenario's task (:mod:`wsort.motion.best_bound`) at the cell's competition
    limits, from the cubes where the scenario puts them (ground truth: scoring only); ``nan`` when some cube
    or pad cannot be reached at all.

    Args:
        placing: Where each colour goes (default: the cell's pads).
        q_views: A sequential task's viewing configurations, shape (k, n): its viewing stops are the best of
            them (default: the capture configuration).
        pushes: The run's singulation pushes, each (its stops [rad] (k, n), the pushed cube's start (x, y) [m],
            where physics had it after the push (x, y) [m], its yaw then [rad]): the bound then includes their
            stops, and the pushed cube is picked after its push, from there (see :mod:`wsort.motion.best_bound`).
    """
    from wsort.errors import UnreachableError
    from wsort.motion.best_bound import PushStops, Target, best_bound
    from wsort.motion.planner import MotionPlanner
    from wsort.sim.scenarios import placements
    from wsort.sort.placing import Placing

    placing = placing if placing is not None else Placing.of(cell)
    targets = [Target(pl.x, pl.y, pl.yaw, place) for pl in placements(cell, scenario, seed, cubes)
               if (place := placing.target(pl.color)) is not None]
    stops = []
    for q_stops, start, end, yaw in pushes:
        if not targets:
            break
        i = min(range(len(targets)), key=lambda k: math.hypot(targets[k].x - start[0], targets[k].y - start[1]))
        targets[i] = Target(end[0], end[1], yaw, targets[i].pad)
        stops.append(PushStops(np.asarray(q_stops), i))
    try:
        return best_bound(MotionPlanner(cell, places=placing.places), q_capture, targets,
                          sequential=scenario.mode == "sequential", q_view=q_views, pushes=stops).seconds
    except UnreachableError:
        return math.nan


def push_stops(records: Sequence[Any], pushed: Sequence[tuple[Any, tuple[float, float]]],
                starts: dict[int, np.ndarray], yaws: dict[int, float]
                ) -> list[tuple[np.ndarray, tuple[float, float], tuple[float, float], float]]:
    """The pushes made, for :func:`task_best_bound`: stops, the pushed cube's start, its end and yaw (physics).
    A push the run did not finish (no stops, or not seen from the capture pose after it) is left out."""
    out = []
    for rec, (cube, end) in zip(records, pushed, strict=False):
        if cube is None or len(rec.stops) < 3 or id(cube) not in yaws:
            continue
        x0, y0 = starts[id(cube)][:2]
        out.append((np.array(rec.stops), (float(x0), float(y0)), end, yaws[id(cube)]))
    return out


__all__ = ["best_of", "push_stops", "task_best_bound"]
