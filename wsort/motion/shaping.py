"""Path shaping: a move's geometry from time-optimal per-joint profiles (ruckig), before TOPP-RA times it.

A pick or place starts or ends with a straight vertical part near the table, during which the waist (and
so the whole transfer) must wait. A joint-space polyline with corner blends turns every joint over the same
stretch of path, so at the top of a vertical part the waist starts slowly while the other joints reverse;
its best timing stays well above the slowest joint's bang-bang bound. Here the geometry comes from a design
trajectory instead:

1. each vertical part is a curve ``q(z) = q0 + b z + c z^2`` through three IK solutions (stop, middle, top
   of the part; the quadratic term follows the joint-space bow of a Cartesian line), travelled from or to
   rest at the constant vertical acceleration the joint limits allow;
2. between the tops of the two vertical parts, ruckig's time-optimal, time-synchronised profile with
   the velocity and acceleration limits (and a jerk limit, ``SHAPING_JERK``: steps of acceleration on
   several joints at once jolt a gripped cube in physics) joins their states exactly, optionally through a
   raised via state (height over the table's cubes).

The design is itself within the limits, so it is one feasible timing of the path; the path is then timed by
TOPP-RA (:mod:`wsort.motion.timing`) like any other, which usually matches it within its 0.5 % acceleration
headroom. The faster of the two is used (:meth:`wsort.motion.shaped_search.ShapedSearch._timed`): the design's own timing
(:meth:`ShapedPath.design_trajectory`, checked like any other) when TOPP-RA finds no parametrization (its
seidel solver fails on a few of these paths, at the step of the accelerations where a vertical part meets a
profile), or when its timing is longer than the design's by more than ``DESIGN_TIMING_SLACK`` (at a sharp bend,
e.g. where a leaning straight part meets its profile, its samples between gridpoints exceed the limits and its
retry scales them down, by half in the worst case seen).
The path parameter ``s`` is the design's time [s].
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, RuckigError
from ruckig import Trajectory as RuckigTrajectory

from wsort.errors import PlanningError
from wsort.motion._toppra import AbstractGeometricPath
from wsort.motion.constants import GRID_POINTS, GRID_POINTS_PER_LINE, KNOT_MERGE_S
from wsort.motion.trajectory import Trajectory, sample_times


@dataclass(frozen=True)
class VerticalPart:
    """A straight vertical part, from its stop (at rest) up to its top: ``q(z) = q_stop + b z + c z^2``.

    Attributes:
        q_stop: Configuration at the stop [rad], shape (n,).
        b: dq/dz at the stop [rad/m]; c: half of d2q/dz2 [rad/m^2].
        height: Height of the part [m].
        accel: Vertical acceleration of the design [m/s^2] (constant from the stop).
    """

    q_stop: np.ndarray
    b: np.ndarray
    c: np.ndarray
    height: float
    accel: float
    lean: tuple[float, float] = (0.0, 0.0)  # horizontal offset of the line per metre of height [m/m] (0: vertical)

    @property
    def duration(self) -> float:
        """Design time from the stop to the top [s]."""
        return math.sqrt(2.0 * self.height / self.accel)

    @property
    def q_top(self) -> np.ndarray:
        return self.q_stop + self.b * self.height + self.c * self.height**2

    @property
    def qd_top(self) -> np.ndarray:
        """Joint velocity at the top, moving up [rad/s]."""
        return (self.b + 2.0 * self.c * self.height) * self.accel * self.duration

    @property
    def qdd_top(self) -> np.ndarray:
        """Joint acceleration at the top [rad/s^2] (the same travelling down: time reversal keeps it)."""
        return self.evaluate(np.array([self.duration]), 2)[0]

    def evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        """q, dq/dt or d2q/dt2 at design times ``t`` [s] from the stop, shape (N, n)."""
        return self.evaluate_orders(t, (order,))[0]

    def evaluate_orders(self, t: np.ndarray, orders: Sequence[int]) -> list[np.ndarray]:
        """:meth:`evaluate` at ``t`` for each of ``orders``, sharing what they have in common."""
        t = np.asarray(t, dtype=float)[:, None]
        a = self.accel
        z = 0.5 * a * t**2
        zd = slope = None
        out = []
        for order in orders:
            if order == 0:
                out.append(self.q_stop + self.b * z + self.c * z**2)
                continue
            if zd is None or slope is None:
                zd, slope = a * t, self.b + 2.0 * self.c * z  # dz/dt, and dq/dz there
            out.append(slope * zd if order == 1 else slope * a + 2.0 * self.c * zd**2)
        return out


def vertical_part(q_stop: np.ndarray, q_mid: np.ndarray, q_top: np.ndarray, height: float,
                  vmax: np.ndarray, amax: np.ndarray, lean: tuple[float, float] = (0.0, 0.0)) -> VerticalPart:
    """The vertical part through ``q_stop`` (z = 0), ``q_mid`` (z = h/2) and ``q_top`` (z = h), timed at
    the largest constant vertical acceleration within the joint limits.

    With ``z = a t^2 / 2``: ``q'' = (b + 2 c z) a + 4 c a z``, so ``|q''_j| <= a (|b_j| + 6 |c_j| h)``; and
    ``|q'_j| <= (|b_j| + 2 |c_j| h) sqrt(2 a h)`` bounds the velocity.
    """
    h = float(height)
    if h <= 0:
        raise PlanningError(f"a vertical part needs a positive height, got {h}")
    q0, qm, q1 = (np.asarray(q, dtype=float) for q in (q_stop, q_mid, q_top))
    # q(z) = q0 + b z + c z^2 through (h/2, qm) and (h, q1)
    c = 2.0 * (q1 - 2.0 * qm + q0) / h**2
    b = (q1 - q0) / h - c * h
    acc_need = np.abs(b) + 6.0 * np.abs(c) * h  # [rad/m] per unit vertical acceleration
    vel_need = np.abs(b) + 2.0 * np.abs(c) * h  # [rad/m] per unit vertical speed
    moving = acc_need > 1e-12
    if not np.any(moving):
        raise PlanningError("a vertical part must move some joint")
    a = float(np.min(amax[moving] / acc_need[moving]))
    vel_moving = vel_need > 1e-12
    if np.any(vel_moving):  # top speed sqrt(2 a h) within every joint's velocity limit
        a = min(a, float(np.min((vmax[vel_moving] / vel_need[vel_moving]) ** 2)) / (2.0 * h))
    return VerticalPart(q0, b, c, h, a, lean)


_Tables = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # knots, starts, P, V, A, J


class Segment:
    """One ruckig profile: piecewise-constant jerk per joint, evaluated in closed form.

    Every joint's phases are merged onto one set of knots, so that on each interval between knots every
    joint has a constant jerk and evaluation is one lookup for all joints. The merged tables are
    built on first use: a search shapes many candidates but evaluates few.

    Args:
        traj: A calculated ruckig trajectory of one section, without braking pre-profiles.
    """

    def __init__(self, traj: RuckigTrajectory) -> None:
        self._traj = traj
        self._duration = float(traj.duration)
        self._dof = int(traj.degrees_of_freedom)
        self._tables: _Tables | None = None

    @property
    def duration(self) -> float:
        return self._duration

    @property
    def dof(self) -> int:
        return self._dof

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position [rad] and velocity [rad/s] at one time ``t`` [s]."""
        p, v, _a = self._traj.at_time(min(max(float(t), 0.0), self._duration))
        return np.asarray(p, dtype=float), np.asarray(v, dtype=float)

    def _table(self) -> _Tables:
        if self._tables is None:
            T = self._duration
            # per joint (rows): its phases' durations, and its state and jerk at the start of each phase (one
            # array of every profile's numbers: t (m phases), p, v, a (m + 1 states), j (m))
            rows = np.array([prof.t + prof.p + prof.v + prof.a + prof.j for prof in self._traj.profiles[0]],
                            dtype=float)
            m = (rows.shape[1] - 3) // 5
            dur, p0, v0, a0 = rows[:, :m], rows[:, m:2 * m], rows[:, 2 * m + 1:3 * m + 1], rows[:, 3 * m + 2:4 * m + 2]
            j0 = rows[:, 4 * m + 3:]
            tk = np.zeros((self._dof, m + 1))  # each joint's phase boundaries
            np.cumsum(dur, axis=1, out=tk[:, 1:])
            tk[:, -1] = T  # the synchronised duration (rounding)
            knots = np.unique(np.minimum(np.maximum(tk.ravel(), 0.0), T))
            starts = knots[:-1] if len(knots) > 1 else knots
            # each joint's phase at every merged start: how many of its boundaries are at or before it, less one
            # (np.searchsorted(tk[j], starts, side="right") - 1, for all joints at once)
            k = np.count_nonzero(tk[None, :, :] <= starts[:, None, None], axis=2) - 1
            np.clip(k, 0, m - 1, out=k)
            cols = np.arange(self._dof)
            tau = starts[:, None] - tk[cols, k]
            pj, vj, aj, jj = p0[cols, k], v0[cols, k], a0[cols, k], j0[cols, k]
            J = jj
            A = aj + jj * tau
            V = vj + aj * tau + 0.5 * jj * tau**2
            P = pj + vj * tau + 0.5 * aj * tau**2 + jj * tau**3 / 6.0
            self._tables = (knots, starts, P, V, A, J)
        return self._tables

    def evaluate(self, t: np.ndarray, order: int) -> np.ndarray:
        """q, dq/dt or d2q/dt2 at times ``t`` [s] in [0, duration], shape (N, n)."""
        return self.evaluate_orders(t, (order,))[0]

    def evaluate_orders(self, t: np.ndarray, orders: Sequence[int]) -> list[np.ndarray]:
        """:meth:`evaluate` at ``t`` for each of ``orders``, the intervals looked up once."""
        _knots, starts, P, V, A, J = self._table()
        t = np.minimum(np.maximum(np.asarray(t, dtype=float), 0.0), self._duration)
        k = np.maximum(np.searchsorted(starts, t, side="right") - 1, 0)
        tau = (t - starts[k])[:, None]
        # (np.take: the rows of V[k], faster)
        Vk, Ak, Jk = np.take(V, k, axis=0), np.take(A, k, axis=0), np.take(J, k, axis=0)
        out = []
        for order in orders:
            if order == 0:
                out.append(np.take(P, k, axis=0) + Vk * tau + 0.5 * Ak * tau**2 + Jk * tau**3 / 6.0)
            elif order == 1:
                out.append(Vk + Ak * tau + 0.5 * Jk * tau**2)
            else:
                out.append(Ak + Jk * tau)
        return out

    def knots(self) -> np.ndarray:
        """Every joint's phase boundaries [s], merged and sorted."""
        return self._table()[0]


def ruckig_segment(p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, v1: np.ndarray,
                   vmax: np.ndarray, amax: np.ndarray, jmax: float = math.inf,
                   a0: np.ndarray | None = None, a1: np.ndarray | None = None) -> Segment:
    """Ruckig's time-optimal, time-synchronised profile from state (p0, v0) to (p1, v1) [rad, rad/s] under
    velocity and acceleration limits and the jerk limit ``jmax`` [rad/s^3] (``inf``: accelerations change
    in steps), starting and ending with accelerations ``a0`` and ``a1`` [rad/s^2] (default zero; ignored
    without a jerk limit)."""
    # (plain floats: the solve itself takes a tenth of the time numpy's small-array calls around it did)
    n = len(p0)
    vm, am = np.asarray(vmax, dtype=float).tolist(), np.asarray(amax, dtype=float).tolist()
    v0l, v1l = np.asarray(v0, dtype=float).tolist(), np.asarray(v1, dtype=float).tolist()
    for name, v in (("start", v0l), ("end", v1l)):
        if any(abs(x) > m * (1.0 + 1e-9) for x, m in zip(v, vm, strict=True)):
            raise PlanningError(f"the {name} velocity {np.round(v, 3).tolist()} rad/s exceeds the limits")
    # a boundary speed exactly at a limit (a cruise state) comes back a rounding error above it
    v_in = [m * (1.0 - 1e-12) for m in vm]
    finite = math.isfinite(jmax)

    def within(x: Sequence[float], lim: Sequence[float]) -> list[float]:
        return [min(max(xi, -li), li) for xi, li in zip(x, lim, strict=True)]  # (as np.minimum(np.maximum(.)))

    inp = InputParameter(n)
    inp.current_position = np.asarray(p0, dtype=float).tolist()
    inp.current_velocity = within(v0l, v_in)
    inp.current_acceleration = within(np.asarray(a0, dtype=float).tolist(), am) if a0 is not None and finite else [0.0] * n
    inp.target_position = np.asarray(p1, dtype=float).tolist()
    inp.target_velocity = within(v1l, v_in)
    inp.target_acceleration = within(np.asarray(a1, dtype=float).tolist(), am) if a1 is not None and finite else [0.0] * n
    inp.max_velocity = vm
    inp.max_acceleration = am
    inp.max_jerk = [float(jmax)] * n
    traj = RuckigTrajectory(n)
    try:
        result = _otg(n).calculate(inp, traj)
    except RuckigError as exc:
        raise PlanningError(f"ruckig rejected the move: {str(exc).strip()}") from exc
    if result not in (Result.Working, Result.Finished):
        raise PlanningError(f"ruckig found no profile between the two states ({result.name})")
    profiles = traj.profiles
    if len(profiles) != 1:
        raise PlanningError(f"ruckig returned {len(profiles)} sections, expected one")
    if any(prof.brake.duration > 0 or prof.accel.duration > 0 for prof in profiles[0]):
        raise PlanningError("ruckig needed a braking pre-profile: a boundary state exceeds the limits")
    return Segment(traj)


@functools.lru_cache(maxsize=8)
def _otg(n: int) -> Ruckig:
    """One ruckig solver per number of joints (it keeps no state between offline calculations)."""
    return Ruckig(n)


class ShapedPath(AbstractGeometricPath):
    """[start vertical part, upwards] -> ruckig segments -> [end vertical part, downwards to its stop].

    The parameter ``s`` is the design time [s]; ``path(s, 1)`` is then the design velocity and
    ``path(s, 2)`` its acceleration, both within the limits the parts were made with.

    Args:
        segments: Consecutive ruckig segments (each starts in the state the previous ends in).
        start: The vertical part leaving the start stop, or ``None`` (the first segment starts at rest).
        end: The vertical part arriving at the goal stop, or ``None``.
    """

    def __init__(self, segments: Sequence[Segment], start: VerticalPart | None = None,
                 end: VerticalPart | None = None) -> None:
        if not segments:
            raise PlanningError("a shaped path needs at least one segment")
        self.start, self.end, self.segments = start, end, list(segments)
        edges = [0.0]
        if start is not None:
            edges.append(start.duration)
        for seg in self.segments:
            edges.append(edges[-1] + seg.duration)
        if end is not None:
            edges.append(edges[-1] + end.duration)
        self._edges = np.array(edges)
        self._dof = segments[0].dof
        self._t_start = start.duration if start is not None else 0.0
        self._t_end_part = end.duration if end is not None else 0.0

    @property
    def dof(self) -> int:
        return self._dof

    @property
    def duration(self) -> float:
        """Design duration [s] (an upper bound of the TOPP-RA timing along this path)."""
        return float(self._edges[-1])

    @property
    def length(self) -> float:
        """Path parameter range [s of design time]."""
        return self.duration

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, self.duration])

    @property
    def vertical_intervals(self) -> list[tuple[float, float]]:
        """(s_from, s_to) of the vertical parts, each starting at its stop."""
        out = []
        if self.start is not None:
            out.append((0.0, self._t_start))
        if self.end is not None:
            out.append((self.duration, self.duration - self._t_end_part))
        return out

    def key_configurations(self) -> np.ndarray:
        """Start, the tops of the vertical parts, the via states, the goal [rad], shape (M, n)."""
        return self(self._edges)

    def __call__(self, path_positions: float | np.ndarray, order: int = 0) -> np.ndarray:
        if np.isscalar(path_positions):
            return self._at(float(path_positions), order)  # type: ignore[arg-type]  # (np.isscalar: a number)
        s = np.clip(np.atleast_1d(np.asarray(path_positions, dtype=float)), 0.0, self.duration)
        if s.ndim == 1 and np.all(s[1:] >= s[:-1]):
            return self._sorted(s, (order,))[0]
        out = np.empty((s.shape[0], self._dof))
        done = np.zeros(s.shape[0], dtype=bool)
        if self.start is not None:
            m = s <= self._t_start
            out[m] = self.start.evaluate(s[m], order)
            done |= m
        if self.end is not None:
            m = ~done & (s >= self.duration - self._t_end_part)
            tau = self.duration - s[m]  # time back from the goal stop: the part is travelled downwards
            vals = self.end.evaluate(tau, order)
            out[m] = -vals if order == 1 else vals
            done |= m
        offset = self._t_start
        for i, seg in enumerate(self.segments):
            last = i == len(self.segments) - 1
            m = ~done & ((s <= offset + seg.duration) | last)
            out[m] = seg.evaluate(s[m] - offset, order)
            done |= m
            offset += seg.duration
        return out

    def derivatives(self, path_positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(path(s, 0), path(s, 1), path(s, 2))``, each part's positions located and looked up once."""
        s = np.clip(np.atleast_1d(np.asarray(path_positions, dtype=float)), 0.0, self.duration)
        if s.ndim == 1 and np.all(s[1:] >= s[:-1]):
            q, d1, d2 = self._sorted(s, (0, 1, 2))
            return q, d1, d2
        return self(s, 0), self(s, 1), self(s, 2)

    def _sorted(self, s: np.ndarray, orders: Sequence[int]) -> list[np.ndarray]:
        """``self(s, order)`` for each of ``orders`` at non-decreasing positions ``s`` (clipped): each part
        takes the run of positions the comparisons of :meth:`__call__` give it, found by bisection and
        sliced, not masked."""
        n, duration = len(s), self.duration
        outs = [np.empty((n, self._dof)) for _ in orders]
        lo, hi = 0, n  # the positions [lo, hi) are not evaluated yet
        if self.start is not None:
            lo = int(np.searchsorted(s, self._t_start, side="right"))  # s <= t_start
            if lo:
                for out, vals in zip(outs, self.start.evaluate_orders(s[:lo], orders), strict=True):
                    out[:lo] = vals
        if self.end is not None:
            hi = max(lo, int(np.searchsorted(s, duration - self._t_end_part, side="left")))  # s >= its start
            if hi < n:  # travelled downwards, back from the goal
                for out, order, vals in zip(outs, orders, self.end.evaluate_orders(duration - s[hi:], orders),
                                            strict=True):
                    out[hi:] = -vals if order == 1 else vals
        offset = self._t_start
        last = len(self.segments) - 1
        for i, seg in enumerate(self.segments):
            if lo >= hi:
                break
            b = hi if i == last else max(lo, min(hi, int(np.searchsorted(s, offset + seg.duration, side="right"))))
            if b > lo:
                for out, vals in zip(outs, seg.evaluate_orders(s[lo:b] - offset, orders), strict=True):
                    out[lo:b] = vals
            lo = b
            offset += seg.duration
        return outs

    def _at(self, s: float, order: int) -> np.ndarray:
        """``self(s, order)`` at one path position: the part it lies on is found by the same comparisons,
        without masks, and evaluated at a one-element array (the same numbers as at an array of positions)."""
        duration = self.duration
        s = min(max(s, 0.0), duration)  # as np.clip
        t = np.array([s])
        if self.start is not None and s <= self._t_start:
            return self.start.evaluate(t, order)[0]
        if self.end is not None and s >= duration - self._t_end_part:
            vals = self.end.evaluate(duration - t, order)[0]  # travelled downwards, back from the goal stop
            return -vals if order == 1 else vals
        offset = self._t_start
        last = len(self.segments) - 1
        for i, seg in enumerate(self.segments):
            if s <= offset + seg.duration or i == last:
                return seg.evaluate(t - offset, order)[0]
            offset += seg.duration
        raise AssertionError("unreachable: the last segment takes every position left")

    def design_trajectory(self, rate_hz: float, slower: float = 1.0) -> Trajectory:
        """The design itself as a trajectory, sampled every ``1 / rate_hz`` s plus its exact end, at rest at both
        ends; ``slower`` >= 1 stretches its time by that factor (velocities / ``slower``, accelerations /
        ``slower``^2). At 1 the time is the path parameter and the design is within the limits it was made with."""
        t = sample_times(self.duration * slower, rate_hz)
        q, qd, qdd = self.derivatives(t / slower)
        qd /= slower
        qdd /= slower**2
        qd[0], qd[-1] = 0.0, 0.0
        return Trajectory(t, q, qd, qdd)

    def gridpoints(self, n_total: int = GRID_POINTS) -> np.ndarray:
        """TOPP-RA gridpoints [s]: every part boundary and every phase boundary of the segments (where
        accelerations step), with points in between in proportion to time."""
        marks = [self._edges]
        offset = self._t_start
        for seg in self.segments:
            marks.append(offset + seg.knots())
            offset += seg.duration
        knots = np.unique(np.concatenate(marks))
        knots = knots[(knots >= 0) & (knots <= self.duration)]
        # phase boundaries of different joints can fall a rounding error apart: a tiny interval is one of
        # TOPP-RA's failure modes, so boundaries closer than KNOT_MERGE_S are one gridpoint
        ks = knots.tolist()
        kept, at = [0], ks[0]
        for i in range(1, len(ks)):
            if ks[i] - at >= KNOT_MERGE_S:
                kept.append(i)
                at = ks[i]
        if ks[-1] - ks[kept[-1]] > 0:
            if len(kept) > 1 and ks[-1] - ks[kept[-1]] < KNOT_MERGE_S:
                kept[-1] = len(ks) - 1
            else:
                kept.append(len(ks) - 1)
        knots = knots[kept]
        # each interval of at least 1e-9 s: k points after its start, np.linspace(a, b, k + 1)[1:] (the same
        # arithmetic: a + i (b - a) / k, the last one b), for all intervals at once
        a, b = knots[:-1], knots[1:]
        width = b - a
        wide = width >= 1e-9
        a, b, width = a[wide], b[wide], width[wide]
        k = np.maximum(np.where(width < 0.05 * self.duration, 2, GRID_POINTS_PER_LINE),
                       np.rint(n_total * width / self.duration).astype(np.intp))
        first = np.cumsum(k) - k  # where each interval's points begin
        i = (np.arange(int(k.sum())) - np.repeat(first, k) + 1).astype(float)  # 1 .. k per interval
        pts = i * np.repeat(width / k, k) + np.repeat(a, k)
        pts[first + k - 1] = b
        g = np.concatenate([knots[:1], pts])
        g[0], g[-1] = 0.0, self.duration
        keep = np.concatenate([[True], np.diff(g) > 1e-9])
        g = g[keep]
        g[-1] = self.duration
        return g


__all__ = ["Segment", "ShapedPath", "VerticalPart", "ruckig_segment", "vertical_part"]
