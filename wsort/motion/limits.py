"""Joint limits as time bounds, and checking trajectories against them.

The figure of merit of a move is its duration divided by :func:`lower_bound`: between two stops no
trajectory, whatever its path, can be faster than the slowest joint moving rest-to-rest on its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wsort.motion.constants import LIMIT_ABS_TOL, LIMIT_REL_TOL
from wsort.motion.trajectory import Trajectory


def bang_bang_time(d: float, v: float, a: float) -> float:
    """Least time [s] to move one joint by ``d`` [rad] from rest to rest with |qd| <= v, |qdd| <= a.

    Full acceleration then full deceleration reaches speed sqrt(a d) at mid-way; when that would exceed
    ``v`` (d > v^2 / a) the joint cruises at ``v`` in between::

        t = 2 sqrt(d / a)        if d <= v^2 / a      (triangular profile)
        t = d / v + v / a        otherwise            (trapezoidal profile)

    Args:
        d: Displacement [rad] (its sign is ignored).
        v: Velocity limit [rad/s], > 0.
        a: Acceleration limit [rad/s^2], > 0.
    """
    d = abs(float(d))
    if v <= 0 or a <= 0:
        raise ValueError(f"limits must be positive, got v={v}, a={a}")
    if d <= v * v / a:
        return 2.0 * math.sqrt(d / a)
    return d / v + v / a


def lower_bound(q_from: np.ndarray, q_to: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> float:
    """Lower bound [s] on the duration of any rest-to-rest motion from ``q_from`` to ``q_to``.

    Args:
        q_from: Start configuration [rad], shape (n,).
        q_to: End configuration [rad], shape (n,).
        vmax: Velocity limits [rad/s], shape (n,).
        amax: Acceleration limits [rad/s^2], shape (n,).

    Returns:
        The slowest joint's :func:`bang_bang_time`.
    """
    d = np.abs(np.asarray(q_to, dtype=float) - np.asarray(q_from, dtype=float))
    return max((bang_bang_time(di, vi, ai) for di, vi, ai in zip(d, vmax, amax, strict=True)), default=0.0)


def lower_bound_many(q_from: np.ndarray, q_to: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Vectorized :func:`lower_bound` from one start to many ends.

    Args:
        q_from: shape (n,).
        q_to: shape (K, n).
        vmax, amax: shape (n,).

    Returns:
        Lower bounds [s], shape (K,).
    """
    return lower_bound_matrix(np.asarray(q_from, dtype=float)[None, :], q_to, vmax, amax)[0]


def lower_bound_matrix(q_from: np.ndarray, q_to: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Vectorized :func:`lower_bound` from every one of many starts to every one of many ends.

    Args:
        q_from: shape (M, n).
        q_to: shape (K, n).
        vmax, amax: shape (n,).

    Returns:
        Lower bounds [s], shape (M, K).
    """
    d = np.abs(np.atleast_2d(q_to)[None, :, :] - np.atleast_2d(q_from)[:, None, :])
    v, a = np.asarray(vmax, dtype=float), np.asarray(amax, dtype=float)
    tri = 2.0 * np.sqrt(d / a)
    trap = d / v + v / a
    return np.max(np.where(d <= v * v / a, tri, trap), axis=2)


@dataclass(frozen=True)
class LimitReport:
    """How far a trajectory goes relative to its limits.

    Attributes:
        velocity_ratio: max over samples and joints of |qd| / vmax.
        acceleration_ratio: max over samples and joints of |qdd| / amax, where |qdd| is also bounded
            below by the mean acceleration |qd[k+1] - qd[k]| / (t[k+1] - t[k]) between samples.
        worst_joint_velocity: Index of the joint where ``velocity_ratio`` is reached.
        worst_joint_acceleration: Index of the joint where ``acceleration_ratio`` is reached.
    """

    velocity_ratio: float
    acceleration_ratio: float
    worst_joint_velocity: int
    worst_joint_acceleration: int

    @property
    def ok(self) -> bool:
        """True when both ratios are within 1 + LIMIT_REL_TOL."""
        return self.velocity_ratio <= 1.0 + LIMIT_REL_TOL and self.acceleration_ratio <= 1.0 + LIMIT_REL_TOL


def check_limits(traj: Trajectory, vmax: np.ndarray, amax: np.ndarray) -> LimitReport:
    """Compare every sample of ``traj`` with the limits (``LIMIT_ABS_TOL`` is forgiven as numeric noise).

    Args:
        traj: The trajectory.
        vmax: [rad/s], shape (n,).
        amax: [rad/s^2], shape (n,).
    """
    # Per joint the largest |qd| (|qdd|) is reduced first and then forgiven its tolerance and divided by the
    # limit: both steps are monotone (so are their roundings), so this is the largest ratio of any sample, exactly,
    # for a fraction of the arithmetic over every sample.
    v = np.maximum(np.max(np.abs(traj.qd), axis=0) - LIMIT_ABS_TOL, 0.0) / np.asarray(vmax)
    acc = np.max(np.abs(traj.qdd), axis=0)
    if len(traj.t) > 1:
        # the mean acceleration between samples (mean value theorem) catches velocity jumps that the
        # sampled accelerations cannot show
        mean = np.abs(np.diff(traj.qd, axis=0)) / np.diff(traj.t)[:, None]
        acc = np.maximum(acc, np.max(mean, axis=0))
    a = np.maximum(acc - LIMIT_ABS_TOL, 0.0) / np.asarray(amax)
    iv = int(np.argmax(v)) if v.size else 0
    ia = int(np.argmax(a)) if a.size else 0
    return LimitReport(float(v.max(initial=0.0)), float(a.max(initial=0.0)), iv, ia)
