"""tests/bench_motion.py's --phases timers: they see the steps of real picks and places, and leave the planner as
it was."""

from __future__ import annotations

import math

from bench_motion import PHASES, phases_timed, plan_sequence

from wsort.config import load_cell
from wsort.motion.planner import MotionPlanner


def test_phases_time_the_steps_of_each_move_then_restore_the_planner() -> None:
    before = {(cls, name): cls.__dict__[name] for cls, name in [*PHASES, (MotionPlanner, "plan_pick")]}
    planner = MotionPlanner(load_cell())
    cubes = [(p, *planner.cell.points[p], math.radians(10.0), "red") for p in "AB"]
    with phases_timed() as (seconds, calls):
        out = plan_sequence(planner, cubes)
    assert [name for name, moves, _t in out if moves is not None] == ["A", "B"]
    assert calls[("pick", "total")] == calls[("place", "total")] == 2
    assert calls[("pick", "check_path")] >= 2 and calls[("place", "_slot_candidates")] == 2
    # one scene per pick and per place: the returns to the capture pose (their scenes too) are in neither
    assert calls[("pick", "scene")] == calls[("place", "scene")] == 2
    assert seconds[("place", "check_path")] < seconds[("place", "total")]
    assert {(cls, name): cls.__dict__[name] for cls, name in before} == before
