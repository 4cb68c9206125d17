"""A joint-space path through waypoints: straight segments joined by parabolic corner blends.

The path is parametrized by ``s`` [rad], the arc length of the polyline through the waypoints (the
blends keep that parameter range). Each corner ``k`` (interior waypoint ``W_k`` at ``s_k``, incoming
unit direction ``u_in``, outgoing ``u_out``) is replaced over ``[s_k - b, s_k + b]`` by

    q(s) = W_k + u_in (s - s_k) + (u_out - u_in) (s - s_k + b)^2 / (4 b),

the path-space analogue of a linear-segment-parabolic-blend: ``dq/ds`` turns linearly from ``u_in`` to
``u_out`` and ``d2q/ds2 = (u_out - u_in) / (2 b)`` is constant in the blend, zero on the straight pieces.
The path is C1 (no velocity jumps at any path speed) and passes within ``|u_out - u_in| b / 4`` of the
corner. A symmetric blend is the best one can do: ending on the outgoing line ``b_out`` after the corner
forces ``max |q''| >= |u_out - u_in| / (2 b_out)`` whatever the blend's length before it, so a longer
incoming side only moves the turn earlier without easing it.

Blends are given per corner as a fraction ``f`` in [0, 1] of the shorter adjacent segment (``b = f
min(L_in, L_out)``); two blends sharing a segment are scaled down together when they would overlap.
``f = 0`` keeps the corner sharp, so the path (and the timed trajectory) stops there.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wsort.errors import PlanningError
from wsort.motion._toppra import AbstractGeometricPath
from wsort.motion.constants import (
    COLLINEAR_TOL,
    DEFAULT_BLEND,
    GENTLE_TURN,
    GRID_POINTS,
    GRID_POINTS_PER_BLEND,
    GRID_POINTS_PER_LINE,
    WAYPOINT_MERGE_TOL,
)

Blend = float


def merge_waypoints(waypoints: np.ndarray, blends: Sequence[Blend] | None = None
                    ) -> tuple[np.ndarray, list[Blend]]:
    """Drop waypoints within ``WAYPOINT_MERGE_TOL`` (max-norm) of the previous kept one.

    Args:
        waypoints: shape (M, n) [rad].
        blends: One fraction per interior waypoint (M - 2 of them), or ``None`` for the default.

    Returns:
        The kept waypoints, shape (K, n), and the blends of their interior ones (K - 2). The last
        waypoint is always kept (a dropped near-duplicate of it is the one before).
    """
    W = np.asarray(waypoints, dtype=float)
    if W.ndim != 2 or W.shape[0] < 1 or not np.all(np.isfinite(W)):
        raise PlanningError(f"waypoints must be a finite (M, n) array, got shape {W.shape}")
    m = W.shape[0]
    if blends is None:
        blends = [DEFAULT_BLEND] * max(m - 2, 0)
    if len(blends) != max(m - 2, 0):
        raise PlanningError(f"expected {max(m - 2, 0)} corner blends for {m} waypoints, got {len(blends)}")
    keep = [0]
    for i in range(1, m):
        if np.max(np.abs(W[i] - W[keep[-1]])) > WAYPOINT_MERGE_TOL:
            keep.append(i)
    if m > 1 and keep[-1] != m - 1:
        keep[-1] = m - 1  # the goal is exact; the near-duplicate before it goes
    kept_blends = [blends[i - 1] for i in keep[1:-1]]
    return W[keep], kept_blends


class BlendedPath(AbstractGeometricPath):
    """A polyline in joint space with parabolic corner blends (see the module docstring).

    Args:
        waypoints: shape (M, n) [rad], M >= 2, consecutive ones distinct (see :func:`merge_waypoints`).
        blends: One fraction in [0, 1] per interior waypoint, of the shorter adjacent segment;
            ``None`` for ``DEFAULT_BLEND`` everywhere.
    """

    def __init__(self, waypoints: np.ndarray, blends: Sequence[Blend] | None = None) -> None:
        W = np.asarray(waypoints, dtype=float)
        if W.ndim != 2 or W.shape[0] < 2:
            raise PlanningError(f"a path needs at least 2 waypoints, got shape {W.shape}")
        m = W.shape[0]
        seg = np.diff(W, axis=0)
        L = np.linalg.norm(seg, axis=1)  # [rad]
        if np.any(L <= 0):
            raise PlanningError("consecutive waypoints must differ (merge duplicates first)")
        u = seg / L[:, None]
        if blends is None:
            blends = [DEFAULT_BLEND] * (m - 2)
        if len(blends) != m - 2:
            raise PlanningError(f"expected {m - 2} corner blends for {m} waypoints, got {len(blends)}")
        f = np.clip(np.asarray(blends, dtype=float).reshape(-1), 0.0, 1.0)
        b = f * np.minimum(L[:-1], L[1:])  # half-length of each corner's blend [rad]
        # segment k is shared by corners k and k + 1: scale both down when they would overlap
        for k in range(1, m - 2):
            total = b[k - 1] + b[k]
            if total > L[k]:
                b[k - 1] *= L[k] / total
                b[k] *= L[k] / total
        self._W, self._u, self._L = W, u, L
        self._s_nodes = np.concatenate([[0.0], np.cumsum(L)])  # s at each waypoint
        self._dof = W.shape[1]
        self._pieces: list[tuple[float, float, str, tuple]] = []  # (s_start, s_end, kind, data)
        s_cursor = 0.0
        self.sharp_corners: list[int] = []  # interior waypoints without a blend where the direction changes
        for k in range(1, m - 1):
            bk = float(b[k - 1])
            s_k = float(self._s_nodes[k])
            if np.linalg.norm(u[k] - u[k - 1]) >= COLLINEAR_TOL and bk <= 0:
                self.sharp_corners.append(k)
            if np.linalg.norm(u[k] - u[k - 1]) < COLLINEAR_TOL or bk <= 0:
                if s_k > s_cursor:  # every waypoint is a piece boundary (hence a gridpoint)
                    self._pieces.append((s_cursor, s_k, "line", ()))
                    s_cursor = s_k
                continue
            if s_k - bk > s_cursor:
                self._pieces.append((s_cursor, s_k - bk, "line", ()))
            self._pieces.append((s_k - bk, s_k + bk, "blend", (W[k] - bk * u[k - 1], u[k - 1], u[k], bk)))
            s_cursor = s_k + bk
        if self._s_nodes[-1] > s_cursor:
            self._pieces.append((s_cursor, float(self._s_nodes[-1]), "line", ()))
        self._starts = np.array([p[0] for p in self._pieces])
        # per-piece arrays for the vectorised evaluation (lines get harmless placeholders)
        n = len(self._pieces)
        self._is_blend = np.array([kind == "blend" for _, _, kind, _ in self._pieces])
        self._blend_q0 = np.zeros((n, self._dof))
        self._blend_uin = np.zeros((n, self._dof))
        self._blend_du = np.zeros((n, self._dof))
        self._blend_b = np.ones(n)
        for i, (_, _, kind, data) in enumerate(self._pieces):
            if kind == "blend":
                q0, u_in, u_out, bk = data
                self._blend_q0[i], self._blend_uin[i], self._blend_du[i], self._blend_b[i] = q0, u_in, u_out - u_in, bk

    # ---------------------------------------------------------------- toppra interface
    @property
    def dof(self) -> int:
        return self._dof

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, float(self._s_nodes[-1])])

    @property
    def length(self) -> float:
        """Path parameter range [rad] (the polyline's joint-space length)."""
        return float(self._s_nodes[-1])

    @property
    def pieces(self) -> list[tuple[float, float, str]]:
        """(s_start, s_end, "line" | "blend") of every piece, in order."""
        return [(a, b, kind) for a, b, kind, _ in self._pieces]

    def __call__(self, path_positions: float | np.ndarray, order: int = 0) -> np.ndarray:
        """Position [rad], dq/ds or d2q/ds2 at path positions ``s``; shape (N, n), or (n,) for a scalar.

        Vectorised over ``s``: every sample's piece is found once, then the line and blend formulas are
        evaluated on gathered per-piece arrays (no loop over pieces).
        """
        scalar = np.isscalar(path_positions)
        s = np.clip(np.atleast_1d(np.asarray(path_positions, dtype=float)), 0.0, self.length)
        idx = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, len(self._pieces) - 1)
        is_blend = self._is_blend[idx]
        k = np.clip(np.searchsorted(self._s_nodes, s, side="right") - 1, 0, len(self._L) - 1)
        if order == 0:
            line = self._W[k] + self._u[k] * (s - self._s_nodes[k])[:, None]
        elif order == 1:
            line = self._u[k]
        else:
            line = np.zeros((s.shape[0], self._dof))
        if not np.any(is_blend):
            out = line
        else:
            b = self._blend_b[idx][:, None]
            u_in, du = self._blend_uin[idx], self._blend_du[idx]
            sig = np.clip(s - self._starts[idx], 0.0, 2.0 * self._blend_b[idx])[:, None]
            if order == 0:
                blend = self._blend_q0[idx] + u_in * sig + du * sig**2 / (4.0 * b)
            elif order == 1:
                blend = u_in + du * sig / (2.0 * b)
            else:
                blend = du / (2.0 * b)
            out = np.where(is_blend[:, None], blend, line)
        return out[0] if scalar else out

    def derivatives(self, path_positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(path(s, 0), path(s, 1), path(s, 2))``."""
        return self(path_positions, 0), self(path_positions, 1), self(path_positions, 2)

    def _eval_line(self, s: np.ndarray, order: int) -> np.ndarray:
        k = np.clip(np.searchsorted(self._s_nodes, s, side="right") - 1, 0, len(self._L) - 1)
        if order == 0:
            return self._W[k] + self._u[k] * (s - self._s_nodes[k])[:, None]
        if order == 1:
            return self._u[k]
        return np.zeros((s.shape[0], self._dof))

    def gridpoints(self, n_total: int = GRID_POINTS) -> np.ndarray:
        """TOPP-RA gridpoints [rad]: every piece boundary, and points inside each piece.

        A piece of length ``l`` gets ``round(n_total l / length)`` intervals, at least
        ``GRID_POINTS_PER_BLEND`` for a blend (curvature is where the limits bind) and
        ``GRID_POINTS_PER_LINE`` for a straight piece.
        """
        pts = [np.zeros(1)]
        for i, (s0, s1, kind, _) in enumerate(self._pieces):
            least = GRID_POINTS_PER_LINE
            if kind == "blend":  # a blend that barely turns (inside a vertical chain) needs few points
                turn = float(np.linalg.norm(self._blend_du[i]))
                least = GRID_POINTS_PER_BLEND if turn > GENTLE_TURN else GRID_POINTS_PER_LINE
            k = max(least, int(round(n_total * (s1 - s0) / self.length)))
            pts.append(np.linspace(s0, s1, k + 1)[1:])
        g = np.concatenate(pts)
        g[-1] = self.length
        keep = np.concatenate([[True], np.diff(g) > 1e-12 * max(1.0, self.length)])
        g = g[keep]
        g[-1] = self.length
        return g


def _eval_blend(sigma: np.ndarray, data: tuple, order: int) -> np.ndarray:
    """Evaluate one blend at ``sigma = s - (s_k - b)`` in [0, 2 b] (see the module docstring)."""
    q_start, u_in, u_out, b = data
    sig = np.clip(sigma, 0.0, 2.0 * b)[:, None]
    if order == 0:
        return q_start + u_in * sig + (u_out - u_in) * sig**2 / (4.0 * b)
    if order == 1:
        return u_in + (u_out - u_in) * sig / (2.0 * b)
    return np.broadcast_to((u_out - u_in) / (2.0 * b), (sig.shape[0], u_in.shape[0])).copy()
