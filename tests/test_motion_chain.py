"""A place that knows where the arm goes next chooses its slot and wrist turn for both moves together."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wsort.config import load_cell
from wsort.motion.limits import lower_bound_many
from wsort.motion.planner import MotionPlanner


@pytest.fixture(scope="module")
def planner() -> MotionPlanner:
    return MotionPlanner(load_cell())


def _after(planner: MotionPlanner, q: np.ndarray, nxt: np.ndarray) -> float:
    return float(np.min(lower_bound_many(q, nxt, planner.vmax, planner.amax)))


CASES = [("green", "A", "C", 30.0), ("green", "C", "B", 0.0), ("blue", "D", "A", 0.0), ("red", "A", "C", 40.0),
         ("blue", "C", "B", -40.0)]  # pad, cube picked (at yaw [deg]), cube picked next (at 15 deg - yaw)


def test_place_toward_the_next_grasp_is_no_worse_for_both_moves(planner: MotionPlanner) -> None:
    """Design time of the place plus the bound of the next move, with ``then`` against without it: never worse
    (the search minimises exactly that), and better in these cases by 0.1 s or more in all (the slot and the
    wrist turn nearer the next cube; without ``then`` the release would be the fastest on its own)."""
    gained = 0.0
    for pad, first, second, yaw_deg in CASES:
        x, y = planner.cell.points[first]
        pick = planner.plan_pick(planner.capture_configuration(), x, y, math.radians(yaw_deg))
        nx, ny = planner.cell.points[second]
        nxt = planner.grasp_goals(pick.trajectory.end, nx, ny, None, math.radians(15.0 - yaw_deg))
        alone = planner.plan_place(pick.trajectory.end, pad)
        chained = planner.plan_place(pick.trajectory.end, pad, then=nxt)
        cost_alone = alone.duration_s + _after(planner, alone.trajectory.end, nxt)
        cost_chained = chained.duration_s + _after(planner, chained.trajectory.end, nxt)
        assert cost_chained <= cost_alone + 0.01, (pad, first, second)  # (TOPP-RA's timing vs the design: headroom)
        gained += cost_alone - cost_chained
    assert gained > 0.1


def test_an_empty_then_is_no_then(planner: MotionPlanner) -> None:
    x, y = planner.cell.points["C"]
    pick = planner.plan_pick(planner.capture_configuration(), x, y, 0.0)
    a = planner.plan_place(pick.trajectory.end, "green")
    b = planner.plan_place(pick.trajectory.end, "green", then=np.empty((0, planner.kin.nq)))
    np.testing.assert_array_equal(a.trajectory.q, b.trajectory.q)
