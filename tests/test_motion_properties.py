"""Property tests (hypothesis, derandomized): the lower bound and TOPP-RA timing agree where they must."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from wsort.motion.limits import bang_bang_time, lower_bound
from wsort.motion.path import BlendedPath
from wsort.motion.timing import time_path

RATE = 240.0
joint = st.floats(-2.5, 2.5, allow_nan=False)
config = st.lists(joint, min_size=6, max_size=6).map(np.array)
limit = st.floats(0.3, 3.0)


@settings(max_examples=200, derandomize=True, deadline=None)
@given(d=st.floats(0.0, 10.0), v=limit, a=limit)
def test_bang_bang_time_is_the_rest_to_rest_optimum(d: float, v: float, a: float) -> None:
    t = bang_bang_time(d, v, a)
    # triangle (never reaches v) or trapezoid (cruises at v): the distance covered in t is exactly d
    t_acc = min(t / 2, v / a)
    covered = a * t_acc**2 + a * t_acc * (t - 2 * t_acc)
    assert abs(covered - d) <= 1e-9 * max(1.0, d)
    assert bang_bang_time(d * 1.1 + 1e-6, v, a) > t  # farther takes longer


@settings(max_examples=25, derandomize=True, deadline=None)
@given(q0=config, q1=config, v=limit, a=limit)
def test_a_straight_joint_move_is_timed_at_its_lower_bound(q0: np.ndarray, q1: np.ndarray, v: float, a: float) -> None:
    if np.max(np.abs(q1 - q0)) < 1e-3:
        return
    vmax, amax = np.full(6, v), np.full(6, a)
    traj = time_path(np.stack([q0, q1]), vmax, amax, RATE)
    lb = lower_bound(q0, q1, vmax, amax)
    assert traj.duration >= lb - 1.5 / RATE  # no trajectory beats the bound (up to one sample)
    # and on a straight line TOPP-RA reaches it, but for its grid: its path acceleration is constant between
    # gridpoints, so the speed-up and the slow-down each take their whole interval, at most one interval's time
    # at the cruise speed more than bang-bang (a slow 3 rad move over 50 intervals: 0.23 s of 9.76)
    path = BlendedPath(np.stack([q0, q1]), [])
    u = (q1 - q0) / path.length  # dq/ds on the line
    cruise = float(np.min(vmax / np.maximum(np.abs(u), 1e-12)))  # the path speed at the velocity limits [1/s]
    grid_slack = 2 * float(np.max(np.diff(path.gridpoints()))) / cruise
    assert traj.duration <= lb * 1.02 + 2 / RATE + grid_slack
    assert np.all(np.abs(traj.qd) <= v * (1 + 1e-3) + 1e-6)
