"""Timing: bang-bang bounds, TOPP-RA over the awkward-move suite, limits at every sample."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.errors import PlanningError
from wsort.motion.limits import bang_bang_time, check_limits, lower_bound
from wsort.motion.path import BlendedPath
from wsort.motion.timing import rest_to_rest, time_path

RATE = 240.0
SUITE = yaml.safe_load((Path(__file__).parent / "data" / "motion_suite.yaml").read_text())["cases"]


def _limits(case: dict, key: str, default: float) -> np.ndarray:
    v = case.get(key, default)
    return np.full(6, float(v)) if not isinstance(v, list) else np.array(v, dtype=float)


def test_bang_bang_triangular_and_trapezoidal() -> None:
    assert bang_bang_time(0.0, 1.5, 3.0) == 0.0
    assert bang_bang_time(0.75, 1.5, 3.0) == pytest.approx(2 * math.sqrt(0.25))  # d = v^2/a: both forms agree
    assert bang_bang_time(0.75, 1.5, 3.0) == pytest.approx(0.75 / 1.5 + 1.5 / 3.0)
    assert bang_bang_time(0.3, 1.5, 3.0) == pytest.approx(2 * math.sqrt(0.1))
    assert bang_bang_time(-3.0, 1.5, 3.0) == pytest.approx(2.0 + 0.5)
    assert lower_bound(np.zeros(3), np.array([0.1, -3.0, 0.5]), np.full(3, 1.5), np.full(3, 3.0)) == pytest.approx(2.5)


@pytest.mark.parametrize("case", SUITE, ids=[c["name"] for c in SUITE])
def test_suite_within_limits(case: dict) -> None:
    W = np.array(case["waypoints"], dtype=float)
    vmax, amax = _limits(case, "vmax", 1.5), _limits(case, "amax", 3.0)
    lb = lower_bound(W[0], W[-1], vmax, amax)
    for traj in (time_path(W, vmax, amax, RATE, case.get("blends")), rest_to_rest(W, vmax, amax, RATE)):
        rep = check_limits(traj, vmax, amax)
        assert rep.ok, (case["name"], rep)
        np.testing.assert_allclose(traj.q[0], W[0], atol=1e-9)
        np.testing.assert_allclose(traj.q[-1], W[-1], atol=1e-6)
        assert np.all(traj.qd[0] == 0) and np.all(traj.qd[-1] == 0)
        assert traj.duration >= lb * (1 - 2e-3) - 1e-9
        if case.get("hold"):
            assert traj.duration == 0.0
        else:
            assert traj.duration > 0.0
            assert np.all(np.diff(traj.t) <= 1 / RATE + 1e-9)  # sampled at the simulation rate
        # positions integrate the velocities (the sampled trajectory is self-consistent)
        if len(traj.t) > 3:
            qd_fd = np.gradient(traj.q, traj.t, axis=0)
            assert np.max(np.abs(qd_fd[1:-1] - traj.qd[1:-1])) < 0.05 * float(np.max(vmax))


def test_straight_line_is_bang_bang() -> None:
    """A straight joint-space segment is timed as the slowest joint's bang-bang profile."""
    q0, q1 = np.zeros(6), np.array([0.4, -1.2, 0.3, 0.0, 0.2, 0.1])
    v, a = np.full(6, 1.5), np.full(6, 3.0)
    traj = time_path(np.stack([q0, q1]), v, a, RATE)
    assert traj.duration == pytest.approx(lower_bound(q0, q1, v, a), rel=0.02)


def test_blending_beats_stopping() -> None:
    W = np.array(SUITE[9]["waypoints"])
    v, a = np.full(6, 1.5), np.full(6, 3.0)
    assert time_path(W, v, a, RATE).duration < rest_to_rest(W, v, a, RATE).duration


def test_blended_path_is_c1_with_exact_derivatives() -> None:
    rng = np.random.default_rng(3)
    W = rng.uniform(-1, 1, (5, 6))
    path = BlendedPath(W, [0.3, 1.0, 0.7])
    s = np.linspace(0, path.length, 997)[1:-1]
    h = 1e-6
    np.testing.assert_allclose((path(s + h) - path(s - h)) / (2 * h), path(s, 1), atol=1e-5)
    inside = np.array([all(abs(x - b) > 2 * h for a, b, _ in path.pieces for x in (a,)) for x in s])
    d2 = (path(s + h, 1) - path(s - h, 1)) / (2 * h)
    near_boundary = np.array([min(abs(x - p) for a, b, _ in path.pieces for p in (a, b)) < 2 * h for x in s])
    np.testing.assert_allclose(d2[~near_boundary], path(s[~near_boundary], 2), atol=1e-4)
    del inside


@pytest.mark.parametrize("bad", [np.full((2, 6), np.nan), np.zeros((0, 6))])
def test_bad_waypoints_raise(bad: np.ndarray) -> None:
    with pytest.raises(PlanningError):
        time_path(bad, np.full(6, 1.5), np.full(6, 3.0), RATE)


def test_bad_limits_raise() -> None:
    with pytest.raises(PlanningError):
        time_path(np.array([[0.0] * 6, [1.0] * 6]), np.zeros(6), np.full(6, 3.0), RATE)


def test_failed_parametrization_is_not_silent(monkeypatch: pytest.MonkeyPatch) -> None:
    """If TOPP-RA returns nothing, time_path raises rather than returning a trajectory."""
    import wsort.motion.timing as timing

    monkeypatch.setattr(timing, "_toppra_speeds", lambda *a, **k: None)
    with pytest.raises(PlanningError, match="no parametrization"):
        time_path(np.array([[0.0] * 6, [1.0] * 6]), np.full(6, 1.5), np.full(6, 3.0), RATE)


def test_violating_parametrization_is_retimed_within_limits_or_rejected(monkeypatch: pytest.MonkeyPatch) -> None:
    """A parametrization over the limits is never returned: it is re-timed to fit, or rejected."""
    import wsort.motion.timing as timing
    from wsort.motion.limits import check_limits

    real = timing._toppra_speeds
    W = np.array([[0.0] * 6, [1.0] * 6])
    vmax, amax = np.full(6, 1.5), np.full(6, 3.0)
    # speeds doubled: the excess scales with the limits, so the retry asks for lower ones and fits
    monkeypatch.setattr(timing, "_toppra_speeds", lambda *a, **k: 2.0 * real(*a, **k))
    traj = time_path(W, vmax, amax, RATE)
    assert check_limits(traj, vmax, amax).ok
    # never starting from rest (a speed offset at every gridpoint): no scaling fixes it
    monkeypatch.setattr(timing, "_toppra_speeds", lambda *a, **k: real(*a, **k) + 0.5)
    with pytest.raises(PlanningError, match="exceeds its limits"):
        time_path(W, vmax, amax, RATE)


def _random_case(seed: int) -> tuple[BlendedPath, np.ndarray, np.ndarray]:
    """A blended path through 2-5 random waypoints and random limits [rad/s], [rad/s^2]."""
    rng = np.random.default_rng(seed)
    W = np.cumsum(rng.uniform(-0.8, 0.8, (int(rng.integers(2, 6)), 6)), axis=0)
    return BlendedPath(W, [0.5] * (len(W) - 2)), rng.uniform(0.5, 2.0, 6), rng.uniform(1.0, 4.0, 6)


def _toppra_reference(path: object, grid: np.ndarray, vmax: np.ndarray, amax: np.ndarray, sd_start: float,
                      sd_end: float) -> tuple[np.ndarray | None, list[object]]:
    """toppra's own TOPPRA with the joint velocity and (interpolated) acceleration constraints: its speeds
    (None on failure) and its constraint parameters at the gridpoints."""
    from wsort.motion._toppra import toppra

    tc = toppra.constraint
    vel = tc.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1))
    acc = tc.JointAccelerationConstraint(np.stack([-amax, amax], axis=1),
                                         discretization_scheme=tc.DiscretizationType.Interpolation)
    algo = toppra.algorithm.TOPPRA([vel, acc], path, gridpoints=grid, solver_wrapper="seidel",
                                   parametrizer="ParametrizeConstAccel")
    algo.compute_parameterization(sd_start, sd_end)
    data = algo.problem_data
    ok = data.return_code == toppra.algorithm.ParameterizationReturnCode.Ok
    params = [*vel.compute_constraint_params(path, grid), *acc.compute_constraint_params(path, grid)]
    return (np.asarray(data.sd_vec) if ok else None), params


@pytest.mark.parametrize("seed", range(8))
def test_time_optimal_speeds_are_toppras_numbers(seed: int) -> None:
    """The tight-loop TOPP-RA returns exactly what toppra's TOPPRA returns, from the same constraint parameters."""
    from wsort.motion._toppra import GridRows, JointLimitRows, _create_velocity_constraint, time_optimal_speeds

    path, vmax, amax = _random_case(seed)
    grid = path.gridpoints()
    _q, d1, d2 = path.derivatives(grid)
    rows, limits = GridRows(grid, d1, d2), JointLimitRows(vmax, amax)
    for sd_start, sd_end in ((0.0, 0.0), (0.0, 0.3), (0.2, 0.0)):
        ref, params = _toppra_reference(path, grid, vmax, amax, sd_start, sd_end)
        sd = time_optimal_speeds(rows, limits, sd_start, sd_end)
        assert (sd is None) == (ref is None)
        if ref is not None:
            np.testing.assert_array_equal(sd, ref)
    # the constraint parameters handed to the seidel wrapper are toppra's own
    xbound = params[6]
    _a, _b, xb = _create_velocity_constraint(d1, limits.vlim)
    np.testing.assert_array_equal(xbound, np.stack([xb[:, 1], -np.asarray(xb)[:, 0]], axis=1))
    for mine, theirs in zip((rows.a, rows.b, rows.c, limits.F, limits.g), params[7:12], strict=True):
        np.testing.assert_array_equal(mine, theirs)
    assert params[12] is None and params[13] is None


@pytest.mark.parametrize("seed", range(4))
def test_time_optimal_speeds_fail_where_toppra_fails(seed: int) -> None:
    """Start speeds beyond what the path allows: no parametrization, as toppra finds none."""
    from wsort.motion._toppra import GridRows, JointLimitRows, time_optimal_speeds

    path, vmax, amax = _random_case(seed)
    grid = path.gridpoints()
    _q, d1, d2 = path.derivatives(grid)
    for sd_start in (50.0, 1e3):
        ref, _params = _toppra_reference(path, grid, vmax, amax, sd_start, 0.0)
        assert ref is None
        assert time_optimal_speeds(GridRows(grid, d1, d2), JointLimitRows(vmax, amax), sd_start, 0.0) is None


@pytest.mark.parametrize("seed", range(6))
def test_check_limits_is_the_largest_ratio_of_any_sample(seed: int) -> None:
    """check_limits reduces per joint before dividing: the same ratios and joints as sample by sample."""
    from wsort.motion.constants import LIMIT_ABS_TOL
    from wsort.motion.trajectory import Trajectory

    rng = np.random.default_rng(seed)
    n_t = int(rng.integers(1, 40))
    t = np.cumsum(rng.uniform(1e-3, 5e-3, n_t)) - 1e-3
    t[0] = 0.0
    qd, qdd = rng.normal(0, 1, (n_t, 6)), rng.normal(0, 3, (n_t, 6))
    qd[rng.uniform(size=qd.shape) < 0.2] = 0.0  # within the absolute tolerance
    vmax, amax = rng.uniform(0.5, 2, 6), rng.uniform(1, 4, 6)
    rep = check_limits(Trajectory(t, np.zeros((n_t, 6)), qd, qdd), vmax, amax)
    v = np.maximum(np.abs(qd) - LIMIT_ABS_TOL, 0.0) / vmax
    acc = np.abs(qdd)
    if n_t > 1:
        mean = np.abs(np.diff(qd, axis=0)) / np.diff(t)[:, None]
        acc = np.maximum(acc, np.vstack([mean, mean[-1:]]))
    a = np.maximum(acc - LIMIT_ABS_TOL, 0.0) / amax
    assert rep.velocity_ratio == float(v.max()) and rep.acceleration_ratio == float(a.max())
    assert rep.worst_joint_velocity == int(np.argmax(v.max(axis=0)))
    assert rep.worst_joint_acceleration == int(np.argmax(a.max(axis=0)))
