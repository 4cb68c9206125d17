"""Time-optimal timing of joint paths with TOPP-RA, sampled at the simulation rate.

TOPP-RA (reachability analysis) finds the fastest path speed ``sd(s)`` along a geometric path under
``|q'(s) sd| <= vmax`` and ``|q'(s) sdd + q''(s) sd^2| <= amax`` per joint, at gridpoints. Between
gridpoints the path acceleration ``sdd`` is taken constant (``ParametrizeConstAccel``'s model, evaluated
here in vectorized form): with ``x = sd^2`` linear in ``s`` on each interval,

    u_i = (x_{i+1} - x_i) / (2 (s_{i+1} - s_i)),    t_{i+1} = t_i + 2 (s_{i+1} - s_i) / (sd_i + sd_{i+1}).

The constraints are only imposed at gridpoints, so the sampled trajectory is checked against the limits
afterwards; when a sample goes over (by more than ``LIMIT_REL_TOL``) the problem is solved again with
slightly lower limits (``LIMIT_RETRY_SCALES``) and, if that does not help, :class:`PlanningError` is
raised. A violating or empty parametrization never passes silently.

Known TOPP-RA failure modes handled here: duplicate / near-duplicate waypoints are merged
(``WAYPOINT_MERGE_TOL``); short segments get their own gridpoints (every piece boundary is one), so no
piece is skipped by a coarse grid; the path is C1 by construction (:mod:`wsort.motion.path`), so
TOPP-RA never meets a velocity jump it cannot follow.
"""

from __future__ import annotations

import functools
import itertools
import logging
from collections.abc import Sequence
from typing import Protocol

import numpy as np

from wsort.errors import PlanningError
from wsort.motion._toppra import GridRows, JointLimitRows, time_optimal_speeds
from wsort.motion.constants import (
    LIMIT_RETRY_ROOM,
    LIMIT_RETRY_SCALES,
    MIN_PATH_LENGTH,
    REST_TANGENT_TOL,
    TOPPRA_ACCEL_HEADROOM,
)
from wsort.motion.limits import LimitReport, check_limits
from wsort.motion.path import Blend, BlendedPath, merge_waypoints
from wsort.motion.trajectory import Trajectory, sample_times

logger = logging.getLogger(__name__)
logging.getLogger("toppra").setLevel(logging.ERROR)  # toppra warns on every failure; we raise instead


def time_path(waypoints: np.ndarray, vmax: np.ndarray, amax: np.ndarray, rate_hz: float,
              blends: Sequence[Blend] | None = None) -> Trajectory:
    """Time a blended joint path through ``waypoints`` from rest to rest, as fast as the limits allow.

    Args:
        waypoints: Joint waypoints [rad], shape (M, n). Duplicates and near-duplicates are merged.
        vmax: Velocity limits [rad/s], shape (n,).
        amax: Acceleration limits [rad/s^2], shape (n,).
        rate_hz: Sampling rate of the result [Hz] (the simulation rate).
        blends: Corner blends (f_in, f_out), one per interior waypoint (see :class:`BlendedPath`);
            ``None`` for the default.

    Returns:
        The trajectory sampled every ``1 / rate_hz`` s plus its exact end; ``qd`` is 0 at both ends.

    Raises:
        PlanningError: TOPP-RA found no parametrization, or none within the limits at every sample.
    """
    vmax, amax = _limits(vmax, amax, np.asarray(waypoints).shape[-1])
    W, kept = merge_waypoints(waypoints, blends)
    if W.shape[0] < 2 or np.sum(np.linalg.norm(np.diff(W, axis=0), axis=1)) < MIN_PATH_LENGTH:
        return Trajectory.hold(W[-1])
    path = BlendedPath(W, kept)
    if path.sharp_corners:  # the arm must stop there: time the pieces between them rest to rest
        cuts = [0, *path.sharp_corners, W.shape[0] - 1]
        parts = [time_path(W[a:b + 1], vmax, amax, rate_hz, kept[a:b - 1]) for a, b in itertools.pairwise(cuts)]
        return concatenate(parts)
    return time_geometric_path(path, vmax, amax, rate_hz)


class TimablePath(Protocol):
    """A geometric path TOPP-RA can time: toppra's path interface plus its own gridpoints (and q, q', q'' at
    once)."""

    @property
    def dof(self) -> int: ...

    @property
    def length(self) -> float: ...

    @property
    def path_interval(self) -> np.ndarray: ...

    def __call__(self, path_positions: float | np.ndarray, order: int = 0) -> np.ndarray: ...

    def derivatives(self, path_positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]: ...

    def gridpoints(self) -> np.ndarray: ...


def time_geometric_path(path: TimablePath, vmax: np.ndarray, amax: np.ndarray, rate_hz: float) -> Trajectory:
    """Time an already built path (a :class:`BlendedPath` or a shaped path) from rest to rest (see
    :func:`time_path`)."""
    grid = path.gridpoints()
    interval = path.path_interval
    if grid[0] != interval[0] or grid[-1] != interval[1]:
        raise ValueError(f"gridpoints [{grid[0]}, {grid[-1]}] do not span the path {interval}")
    on_grid = _OnGrid(path, grid)
    d1, d2 = on_grid.d1, on_grid.d2
    report: LimitReport | None = None
    sv, sa = 1.0, TOPPRA_ACCEL_HEADROOM  # scales of the velocity and acceleration limits handed to TOPP-RA
    for attempt in range(len(LIMIT_RETRY_SCALES)):
        ends = (_rest_speed(d1[0], d2[0], sa * amax), _rest_speed(d1[-1], d2[-1], sa * amax))
        sd = _toppra_speeds(on_grid, sv * vmax, sa * amax, *ends)
        if sd is None and ends != (0.0, 0.0):  # the largest end speed sits on the constraint: give it room
            sd = _toppra_speeds(on_grid, sv * vmax, sa * amax, 0.0, 0.0)
        if sd is None:  # no parametrization at all: back off bluntly
            sv = sa = LIMIT_RETRY_SCALES[min(attempt + 1, len(LIMIT_RETRY_SCALES) - 1)]
            continue
        traj = _sample(path, grid, sd, rate_hz, on_grid.q_ends)
        report = check_limits(traj, vmax, amax)
        if report.ok:
            if (sv, sa) != (1.0, TOPPRA_ACCEL_HEADROOM):
                logger.debug("limits met with TOPP-RA limits scaled by %.4f (v), %.4f (a)", sv, sa)
            return traj
        # TOPP-RA enforces the limits at its gridpoints; between them the path's curvature can add a few
        # tenths of a percent. The excess scales with the limits: ask for what is missing plus a little room
        # rather than a blunt fraction (which would give away several percent of speed); back off further
        # if that was not enough.
        extra = 1.0 if attempt == 0 else LIMIT_RETRY_SCALES[min(attempt + 1, len(LIMIT_RETRY_SCALES) - 1)]
        sv *= extra * min(1.0, (1.0 - LIMIT_RETRY_ROOM) / max(report.velocity_ratio, 1e-9))
        sa *= extra * min(1.0, (1.0 - LIMIT_RETRY_ROOM) / max(report.acceleration_ratio, 1e-9))
    if report is None:
        raise PlanningError(f"TOPP-RA found no parametrization of a {path.length:.4f} rad path "
                            f"({len(grid)} gridpoints)")
    raise PlanningError(
        f"timed path exceeds its limits even with limits scaled by {LIMIT_RETRY_SCALES[-1]}: "
        f"velocity x{report.velocity_ratio:.3f} (joint {report.worst_joint_velocity}), "
        f"acceleration x{report.acceleration_ratio:.3f} (joint {report.worst_joint_acceleration})")


def rest_to_rest(waypoints: np.ndarray, vmax: np.ndarray, amax: np.ndarray, rate_hz: float) -> Trajectory:
    """The stop-and-go baseline: each segment between consecutive waypoints timed on its own, rest to rest.

    Args:
        waypoints: shape (M, n) [rad]; vmax, amax: shape (n,); rate_hz: [Hz].

    Returns:
        The segments' trajectories one after another (the arm stops at every waypoint).
    """
    vmax, amax = _limits(vmax, amax, np.asarray(waypoints).shape[-1])
    W, _ = merge_waypoints(waypoints)
    if W.shape[0] < 2:
        return Trajectory.hold(W[-1])
    parts = [time_path(W[i:i + 2], vmax, amax, rate_hz) for i in range(W.shape[0] - 1)]
    return concatenate(parts)


def concatenate(parts: Sequence[Trajectory]) -> Trajectory:
    """Trajectories one after another; each must start where (and when at rest) the previous ends."""
    t, q, qd, qdd = [parts[0].t], [parts[0].q], [parts[0].qd], [parts[0].qdd]
    offset = parts[0].duration
    for p in parts[1:]:
        if len(p.t) < 2:
            continue
        t.append(p.t[1:] + offset)
        q.append(p.q[1:])
        qd.append(p.qd[1:])
        qdd.append(p.qdd[1:])
        offset += p.duration
    return Trajectory(np.concatenate(t), np.concatenate(q), np.concatenate(qd), np.concatenate(qdd))


# ---------------------------------------------------------------------------- internals


def _limits(vmax: np.ndarray, amax: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    v = np.broadcast_to(np.asarray(vmax, dtype=float), (n,)).copy()
    a = np.broadcast_to(np.asarray(amax, dtype=float), (n,)).copy()
    if np.any(v <= 0) or np.any(a <= 0) or not (np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
        raise PlanningError(f"limits must be positive and finite, got vmax={v}, amax={a}")
    return v, a


@functools.lru_cache(maxsize=32)
def _constraints(vmax: tuple[float, ...], amax: tuple[float, ...]) -> JointLimitRows:
    """The joint velocity [rad/s] and acceleration [rad/s^2] limits in the form TOPP-RA's LPs take them, built
    once per set of limits (a path is timed against a handful of sets)."""
    return JointLimitRows(np.array(vmax), np.array(amax))


class _OnGrid:
    """``path``'s derivatives q'(s), q''(s) at the TOPP-RA gridpoints ``grid``, evaluated once: the end speeds
    and every parametrization attempt (its constraint coefficients, :class:`GridRows`) ask for them; and the
    positions of both ends [rad], for the sampled trajectory."""

    def __init__(self, path: TimablePath, grid: np.ndarray) -> None:
        self.path, self.grid = path, grid
        q, self.d1, self.d2 = path.derivatives(grid)  # shape (N + 1, n) each
        self.q_ends = q[[0, -1]]
        self.rows = GridRows(grid, self.d1, self.d2)


def _rest_speed(d1: np.ndarray, d2: np.ndarray, amax: np.ndarray) -> float:
    """The path speed at an end of the path at which the arm is at rest, from the path's first and second
    derivatives ``d1 = q'(s)``, ``d2 = q''(s)`` there.

    0 for a path whose tangent ``q'(s)`` is not zero there (a blended path); for a path that itself
    starts at rest (``q'(s) = 0``: a shaped path, parametrized by its design time) any path speed leaves
    the joints at rest, and the largest one the acceleration limits allow, ``|q''(s)| sd^2 <= amax``, is
    the one that does not waste time (starting from ``sd = 0`` would add a needless speed-up).
    """
    if np.max(np.abs(d1)) > REST_TANGENT_TOL:
        return 0.0
    need = np.abs(d2)
    moving = need > 0
    if not moving.any():
        return 0.0
    return float(np.sqrt(np.min(amax[moving] / need[moving])) * (1.0 - LIMIT_RETRY_ROOM))


def _toppra_speeds(on_grid: _OnGrid, vmax: np.ndarray, amax: np.ndarray, sd_start: float = 0.0,
                   sd_end: float = 0.0) -> np.ndarray | None:
    """Path speeds ``sd`` [1/s] at the gridpoints from TOPP-RA between the given end speeds (0: at rest);
    None on failure."""
    limits = _constraints(tuple(vmax.tolist()), tuple(amax.tolist()))
    try:
        sd = time_optimal_speeds(on_grid.rows, limits, sd_start, sd_end)
    except Exception as exc:  # toppra raises bare exceptions from its solvers
        logger.debug("TOPP-RA raised %s: %s", type(exc).__name__, exc)
        return None
    if sd is None or sd.shape != on_grid.grid.shape or not np.all(np.isfinite(sd)):
        return None
    return np.maximum(sd, 0.0)


def _sample(path: TimablePath, ss: np.ndarray, sd: np.ndarray, rate_hz: float,
            q_ends: np.ndarray | None = None) -> Trajectory:
    """Evaluate the constant-path-acceleration parametrization every ``1 / rate_hz`` s (see module doc).

    ``q_ends``: ``path`` at ``ss[0]`` and ``ss[-1]`` [rad], shape (2, n), when already known (the gridpoints'
    evaluation has them: path evaluation is elementwise in ``s``, so they are the same numbers); else evaluated.
    """
    ds = np.diff(ss)
    x = sd**2
    u = (x[1:] - x[:-1]) / (2.0 * ds)  # path acceleration on each interval [1/s^2]
    vsum = sd[:-1] + sd[1:]
    if np.any(vsum <= 0):
        raise PlanningError("TOPP-RA returned a path speed of zero across a whole interval")
    ts = np.concatenate([[0.0], np.cumsum(2.0 * ds / vsum)])
    T = float(ts[-1])
    t = sample_times(T, rate_hz)
    # (np.minimum(np.maximum(.)) and tau * tau: np.clip and tau**2, with less overhead)
    i = np.minimum(np.maximum(np.searchsorted(ts, t, side="right") - 1, 0), len(ds) - 1)
    tau = t - ts[i]
    sd_i, u_i = sd[i], u[i]
    s = np.minimum(np.maximum(ss[i] + sd_i * tau + 0.5 * u_i * (tau * tau), ss[0]), ss[-1])
    v = np.maximum(sd_i + u_i * tau, 0.0)
    q, d1, d2 = path.derivatives(s)
    qd = d1 * v[:, None]
    qdd = d2 * (v * v)[:, None] + d1 * u_i[:, None]
    q[[0, -1]] = path(ss[[0, -1]]) if q_ends is None else q_ends  # the exact ends
    qd[0], qd[-1] = 0.0, 0.0
    return Trajectory(t, q, qd, qdd)
