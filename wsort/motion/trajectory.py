"""A timed joint trajectory: the contract between motion planning and execution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Trajectory:
    """Joint positions, velocities and accelerations sampled at increasing times.

    Attributes:
        t: Sample times [s], shape (N,), ``t[0] == 0``.
        q: Positions [rad], shape (N, n).
        qd: Velocities [rad/s], shape (N, n).
        qdd: Accelerations [rad/s^2], shape (N, n).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.t)
        if n < 1 or self.q.shape[0] != n or self.qd.shape != self.q.shape or self.qdd.shape != self.q.shape:
            raise ValueError("Trajectory arrays must share their first dimension (N) and q, qd, qdd their shape")
        if n > 1 and np.any(np.diff(self.t) <= 0):
            raise ValueError("Trajectory times must increase strictly")

    @property
    def duration(self) -> float:
        """[s]"""
        return float(self.t[-1])

    @property
    def start(self) -> np.ndarray:
        return self.q[0]

    @property
    def end(self) -> np.ndarray:
        return self.q[-1]

    @classmethod
    def hold(cls, q: np.ndarray, duration: float = 0.0) -> Trajectory:
        """Standing still at ``q`` for ``duration`` [s]."""
        q = np.asarray(q, dtype=float)
        z = np.zeros_like(q)
        if duration <= 0:
            return cls(np.zeros(1), q[None], z[None], z[None])
        return cls(np.array([0.0, duration]), np.stack([q, q]), np.stack([z, z]), np.stack([z, z]))


def sample_times(duration: float, rate_hz: float) -> np.ndarray:
    """Sample times [s] every ``1 / rate_hz`` from 0, plus the exact end ``duration`` when it falls between."""
    dt = 1.0 / rate_hz
    n = int(np.floor(duration / dt - 1e-9)) + 1
    t = np.arange(n) * dt
    return np.append(t, duration) if duration - (n - 1) * dt > 1e-9 else t
