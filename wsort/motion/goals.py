"""Goal configurations of a top-down tool: IK branches, tool yaws and wrist turns, ranked by lower bound.

A part of :class:`~wsort.motion.planner.MotionPlanner` (the first of its layers: the route searches
build on it). A cube looks the same every 90 deg, so every tool yaw ``yaw + k 90 deg`` and every IK
branch is a candidate; for a top-down tool these differ only in the joints that turn the tool about its
approach axis and flip the wrist, so one IK solve per branch gives them all. On a pad the yaw is free:
the yaw joint is turned by each of ``PLACE_WRIST_TURNS``. Also the remembered IK of points straight
above a stop, which the vertical parts of every route are made of.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.config import Cell
from wsort.errors import UnreachableError
from wsort.motion import constants as K
from wsort.motion.kinematics import ArmKinematics
from wsort.motion.limits import lower_bound_many
from wsort.motion.moves import GoalCandidate, PlannerOptions, wrap_angle
from wsort.robots.derived import RobotFacts, arm_azimuth


@dataclass(frozen=True)
class VerifiedSolutions:
    """A place's IK solutions, one per branch, checked by forward kinematics: configurations [rad], shape (S, n),
    and their tool yaws [rad], shape (S,)."""

    q: np.ndarray
    yaw: np.ndarray


@dataclass(frozen=True)
class AnyYawGoals:
    """The goals of one place at any yaw, ranked by lower bound: configurations [rad] (K, n), tool yaws [rad]
    (K,), lower bounds from the start [s] (K,)."""

    q: np.ndarray
    yaw: np.ndarray
    lb: np.ndarray

    def candidates(self) -> list[GoalCandidate]:
        yaws, lbs = self.yaw.tolist(), self.lb.tolist()
        return [GoalCandidate(self.q[i], lbs[i], yaws[i]) for i in range(len(lbs))]


class GoalSearch:
    """Goal candidates and the IK they need (see the module docstring); the attributes are the planner's."""

    cell: Cell
    options: PlannerOptions
    kin: ArmKinematics
    vmax: np.ndarray  # [rad/s]
    amax: np.ndarray  # [rad/s^2]
    _amax_plan: np.ndarray  # [rad/s^2] the limits a move is planned with
    _jerk_plan: float  # [rad/s^3]
    _yj: int  # the yaw joint
    _not_yj: np.ndarray  # the other joints' indices
    rate_hz: float
    _pieces: int
    _rng: np.random.Generator
    _above_memo: dict[tuple[tuple[float, ...], float, float, float], np.ndarray]
    _any_yaw_memo: dict[tuple[float, float, float], VerifiedSolutions | None]
    _grasp_yaw_count: int | None
    _grasp_yaw_period: float | None

    facts: RobotFacts  # the kinematics' derived facts

    def _grasp_candidates(self, q_start: np.ndarray, x: float, y: float, z: float, yaw: float, what: str
                          ) -> list[GoalCandidate]:
        """The grasp candidates: yaw + k x the tool's yaw period, or any yaw (free yaw-joint turns)."""
        if self._grasp_yaw_count is None:  # any yaw grasps it: the tool turns as little as it can
            return self._candidates(q_start, x, y, z, None, what, self._free_wrists(q_start))
        period = self._grasp_yaw_period or 0.0
        return self._candidates(q_start, x, y, z, [yaw + k * period for k in range(self._grasp_yaw_count)], what, None)


    def _free_wrists(self, q_start: np.ndarray) -> list[float]:
        """Yaw-joint positions [rad] tried where any tool yaw will do: turns of ``PLACE_WRIST_TURNS`` from the
        start, wrapped into the joint's range."""
        lo, hi = self.kin.lower[self._yj], self.kin.upper[self._yj]
        out = []
        for d in K.PLACE_WRIST_TURNS:
            v = float(q_start[self._yj] + d)
            if v > hi + 1e-9 or v < lo - 1e-9:
                v = wrap_angle(v)
            out.append(v)
        return out

    def _candidates(self, q_start: np.ndarray, x: float, y: float, z: float, yaws: list[float] | None,
                    what: str, wrists: list[float] | None) -> list[GoalCandidate]:
        """Goal configurations for a top-down tool at (x, y, z): every IK branch x every yaw in ``yaws``
        (or, with ``yaws=None``, any yaw: the yaw joint set to each of ``wrists``), ranked by lower bound.

        One IK solution per branch (:meth:`_branch_solutions`); the yaw joint then gives every other tool yaw
        without another solve, in each of its turns that the joint's range allows (one more turn each way for a
        joint of more than a turn). A yaw joint of less than a full turn cannot reach every yaw from one
        solution: each requested yaw is then solved. Every IK solution is checked by forward kinematics; the goals
        turned from it by the yaw joint share its position and down-ness, and their tool yaws follow from its own
        (the yaw joint turns the tool about its approach axis through the tool frame's origin: derive_facts).
        """
        if yaws is None and wrists is not None:  # any yaw: the place's remembered solutions, turned to each wrist
            got = self._any_yaw_goals(q_start, [(x, y)], z, wrists, lambda _xy: what)[0]
            if isinstance(got, UnreachableError):
                raise got
            return got.candidates()
        yj, sign = self._yj, self.facts.yaw_sign
        lo, hi = self.kin.lower - 1e-9, self.kin.upper + 1e-9  # as kin.within_limits
        # the yaw joint turns one IK solution to every yaw when it spans a full turn; else each yaw is solved
        full_turn = hi[yj] - lo[yj] >= 2 * math.pi - 1e-6
        if yaws is None:
            targets = [arm_azimuth(np.array([x, y]), self.facts.azimuth_axis_xy)]
        else:
            targets = [yaws[0]] if full_turn else list(yaws)
        solved: list[tuple[float, np.ndarray]] = []
        for yaw0 in targets:
            try:
                solved += [(yaw0, q) for q in self._branch_solutions(self.kin.top_down(x, y, z, yaw0), q_start, what)]
            except UnreachableError:
                if len(targets) == 1:
                    raise
        if not solved:
            raise UnreachableError(what, "no inverse-kinematics branch inside the joint limits")
        # verify each solution by forward kinematics (cheap, and it catches a model or IK mistake); the yaw joint
        # turns the tool about its approach axis through the tool frame's origin (derive_facts checks it), so
        # its other values keep that position and down-ness and turn the tool's yaw by ``sign`` times as much
        Ts = self.kin.tool_poses(np.array([q for _yaw0, q in solved]))
        ok = self._top_down_at(Ts, x, y, z).tolist()
        yaw_at = self.kin.yaws_of(Ts).tolist()  # each solution's tool yaw [rad]
        blocks, yaw_blocks = [], []
        for (yaw0, q), good_q, yaw_q in zip(solved, ok, yaw_at, strict=True):
            if not good_q:
                continue
            if yaws is None:
                variants = list(wrists) if wrists is not None else [q[yj]]
            else:
                variants = [wrap_angle(q[yj] + sign * (yw - yaw0)) for yw in yaws]  # tool yaw + d <=> yaw joint + sign d
            if hi[yj] - lo[yj] > 2 * math.pi + 1e-6 and yaws is not None:  # the same tool yaws a turn away
                variants += [v + k * 2 * math.pi for v in variants for k in (-1, 1)]
            vs = np.array(variants)
            rows = np.repeat(q[None, :], len(vs), axis=0)
            rows[:, yj] = vs
            blocks.append(rows)
            yaw_blocks.append(yaw_q + sign * (vs - q[yj]))
        if not blocks:
            raise UnreachableError(what, "no inverse-kinematics branch inside the joint limits")
        good, tool_yaws = np.concatenate(blocks), np.concatenate(yaw_blocks)
        inside = np.all((good >= lo) & (good <= hi), axis=1)
        good, tool_yaws = good[inside], tool_yaws[inside]
        kept = _unique(good)
        good, tool_yaws = good[kept], tool_yaws[kept]
        tool_yaws = np.arctan2(np.sin(tool_yaws), np.cos(tool_yaws))  # as yaw_of: in (-pi, pi]
        if yaws is not None:  # and at one of the yaws asked for (a derived branch's yaw joint is set by FK)
            keep = np.min(np.abs(np.angle(np.exp(1j * (tool_yaws[:, None] - np.asarray(yaws)[None, :])))), axis=1) < 1e-4
            good, tool_yaws = good[keep], tool_yaws[keep]
        if not len(good):
            raise UnreachableError(what, "no inverse-kinematics branch inside the joint limits")
        lbs = lower_bound_many(q_start, good, self.vmax, self.amax)
        yaws_out = tool_yaws.tolist()
        return [GoalCandidate(good[i], float(lbs[i]), yaws_out[i]) for i in np.argsort(lbs).tolist()]

    def _any_yaw_goals(self, q_start: np.ndarray, points: Sequence[tuple[float, float]], z: float,
                       wrists: Sequence[float], what: Callable[[tuple[float, float]], str]
                       ) -> list[AnyYawGoals | UnreachableError]:
        """The goals of a top-down tool at each of ``points`` ((x, y) [m], at height ``z`` [m]) at any yaw: every IK
        branch with its yaw joint set to each of ``wrists`` [rad], ranked by lower bound from ``q_start``, as
        :meth:`_candidates` gives them, for all points at once (one lower-bound evaluation for all their goals);
        per point, the error it would raise (``what``: the place's name for it) when none is inside the limits.

        The solutions of a point depend on the point alone (:meth:`_any_yaw_solutions`). Two goals of one point
        are the same goal only on one branch (branches differ in the other joints by ``BRANCH_DISTINCT``) at two
        wrist values within 1e-6 rad: those are merged once, the first kept, as :func:`_unique` would."""
        yj, sign = self._yj, self.facts.yaw_sign
        lo, hi = self.kin.lower - 1e-9, self.kin.upper + 1e-9  # as kin.within_limits
        w = np.array([v for v in wrists if lo[yj] <= v <= hi[yj]], dtype=float)
        w = w[_unique(w[:, None])]
        made: list[tuple[np.ndarray, np.ndarray] | UnreachableError] = []  # per point: its goals and tool yaws
        for xy in points:
            name = what(xy)
            sols = self._any_yaw_solutions(xy[0], xy[1], z, q_start, name)
            inside = (np.zeros(0, dtype=bool) if sols is None else  # (the yaw joint is set to each of w)
                      np.all(((sols.q >= lo) & (sols.q <= hi)) | (np.arange(len(lo)) == yj), axis=1))
            if sols is None or not len(w) or not inside.any():
                made.append(UnreachableError(name, "no inverse-kinematics branch inside the joint limits"))
                continue
            Q, yaw_at = sols.q[inside], sols.yaw[inside]
            rows = np.repeat(Q, len(w), axis=0)  # each branch at every wrist value, in that order
            rows[:, yj] = np.tile(w, len(Q))
            yaw = (yaw_at[:, None] + sign * (w[None, :] - Q[:, yj, None])).ravel()
            made.append((rows, np.arctan2(np.sin(yaw), np.cos(yaw))))  # (as yaw_of: in (-pi, pi])
        blocks = [m[0] for m in made if not isinstance(m, UnreachableError)]
        lbs = lower_bound_many(q_start, np.concatenate(blocks), self.vmax, self.amax) if blocks else np.zeros(0)
        out: list[AnyYawGoals | UnreachableError] = []
        at = 0
        for m in made:
            if isinstance(m, UnreachableError):
                out.append(m)
                continue
            rows, yaw = m
            lb = lbs[at:at + len(rows)]
            at += len(rows)
            order = np.argsort(lb)
            out.append(AnyYawGoals(rows[order], yaw[order], lb[order]))
        return out

    def _any_yaw_solutions(self, x: float, y: float, z: float, q_start: np.ndarray, what: str) -> VerifiedSolutions | None:
        """:meth:`_branch_solutions` of the top-down pose at (x, y, z) [m] whose yaw joint is set by the caller
        (a release on a pad, a suction grasp), each checked by forward kinematics (its position and down-ness; the
        goals turned from it by the yaw joint share them: the joint turns the tool about its approach axis through
        the tool frame's origin, see ``derive_facts``), with its tool yaw; ``None`` when none is reachable.

        They depend on the place alone, not on the start: they are remembered per place (a pad's places are
        solved once per planner, also when unreachable; up to ``ABOVE_CACHE_SIZE`` places)."""
        key = (round(x, 7), round(y, 7), round(z, 7))
        if key not in self._any_yaw_memo:
            if len(self._any_yaw_memo) >= K.ABOVE_CACHE_SIZE:  # (a suction tool's grasps are any-yaw goals too)
                self._any_yaw_memo.pop(next(iter(self._any_yaw_memo)))
            yaw0 = arm_azimuth(np.array([x, y]), self.facts.azimuth_axis_xy)
            try:
                Q = np.array(self._branch_solutions(self.kin.top_down(x, y, z, yaw0), q_start, what))
            except UnreachableError:
                self._any_yaw_memo[key] = None
            else:
                Ts = self.kin.tool_poses(Q)
                ok = self._top_down_at(Ts, x, y, z)
                self._any_yaw_memo[key] = VerifiedSolutions(Q[ok], self.kin.yaws_of(Ts)[ok]) if ok.any() else None
        return self._any_yaw_memo[key]

    def _top_down_at(self, Ts: np.ndarray, x: float, y: float, z: float) -> np.ndarray:
        """Which tool poses ``Ts`` (K, 4, 4) are at (x, y, z) [m] within ``GOAL_POSITION_TOL`` and point down within
        ``GOAL_DOWN_TOL``: the forward-kinematics check of an IK solution (it catches a model or IK mistake)."""
        return ((np.linalg.norm(Ts[:, :3, 3] - (x, y, z), axis=1) < K.GOAL_POSITION_TOL)
                & (self.kin.down_components(Ts) < -1 + K.GOAL_DOWN_TOL))

    def _branch_solutions(self, T: np.ndarray, q_start: np.ndarray, what: str) -> list[np.ndarray]:
        """IK solutions of ``T``, one per branch: the one nearest the start first (:meth:`_ik`), then one per
        other branch: derived from it by the branch's kinematic identity where the robot has one
        (:class:`~wsort.robots.derived.BranchMap`, the yaw joint then set by forward kinematics), else solved
        from the branch's seed turned toward the target. Distinct in the joints other than the yaw joint."""
        kin, yj = self.kin, self._yj
        q0 = self._ik(T, q_start, what)
        out = [q0]
        keep = np.ones(len(q0), dtype=bool)
        keep[yj] = False
        br = kin.branches()
        turned = [kin.seed_for(T, seed, float(az)) for seed, az in zip(br.q, br.azimuths, strict=True)]
        if not turned:
            return out
        k0 = int(np.argmin([np.max(np.abs((q0 - t)[keep])) for t in turned]))  # the branch q0 is on
        m0 = br.maps[k0] if k0 < len(br.maps) else None
        base = q0 if k0 == 0 else (m0.invert(q0) if m0 is not None else None)  # its branch-0 twin
        yaw0 = kin.yaw_of(T)
        for k, seed in enumerate(turned):
            if k == k0:
                continue
            mk = br.maps[k] if k < len(br.maps) else None
            if base is not None and (k == 0 or mk is not None):
                qk = base.copy() if k == 0 else mk.apply(base)  # type: ignore[union-attr]
                qk[yj] = q0[yj]
                qk[yj] += self.facts.yaw_sign * wrap_angle(yaw0 - kin.yaw_of(kin.T_tool_to_base(qk)))
            else:
                sol = kin.solve(T, seed, K.IK_BRANCH_ITERATIONS)
                if sol is None:
                    continue
                qk = sol.q
            if all(np.max(np.abs((qk - q)[keep])) > K.BRANCH_DISTINCT for q in out):
                out.append(qk)
        return out

    def _ik(self, T: np.ndarray, q_near: np.ndarray, what: str) -> np.ndarray:
        """IK from a few good seeds first (the start with its azimuth joint turned to the target, the first
        branch seed), then from the robot's full seed set."""
        x, y = float(T[0, 3]), float(T[1, 3])
        br = self.kin.branches()
        seeds = [self.kin.turned_toward(np.asarray(q_near, dtype=float), x, y)]
        if len(br.q):
            seeds.append(self.kin.turned_toward(br.q[0], x, y, float(br.azimuths[0])))
        for s in seeds[:K.IK_FAST_SEEDS]:
            sol = self.kin.solve(T, s)
            if sol is not None:
                return sol.q
        return self.kin.ik(T, q_near, target=what)

    def _above(self, q: np.ndarray, height: float, lean: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """The configuration with the tool ``height`` [m] above its pose at ``q`` (seeded by q), moved
        ``lean`` x ``height`` sideways (x, y [m/m]; default: straight above)."""
        T = self.kin.T_tool_to_base(q)
        T[0, 3] += lean[0] * height
        T[1, 3] += lean[1] * height
        T[2, 3] += height
        sol = self.kin.solve(T, q)
        if sol is None:
            sol_q = self.kin.ik(T, q, target=f"point {height:.3f} m above ({T[0, 3]:.3f}, {T[1, 3]:.3f})")
            return sol_q
        return sol.q

    def _above_cached(self, q: np.ndarray, height: float, lean: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """:meth:`_above`, remembered. The yaw joint turns the tool about its vertical approach axis, so
        configurations differing only in it share one IK solve: the cache is keyed by the other joints and
        the result carries the yaw joint's offset."""
        yj = self._yj
        key = (tuple(np.round(q[self._not_yj], 10).tolist()), round(height, 6), round(lean[0], 6), round(lean[1], 6))
        hit = self._above_memo.get(key)
        if hit is None:
            hit = self._above(q, height, lean).copy()
            hit[yj] -= q[yj]  # stored relative to the yaw joint of the stop
            if len(self._above_memo) >= K.ABOVE_CACHE_SIZE:
                self._above_memo.pop(next(iter(self._above_memo)))
            self._above_memo[key] = hit
        out = hit.copy()
        out[yj] += q[yj]
        return out


def _unique(qs: np.ndarray) -> list[int]:
    """Indices of the configurations ``qs`` (shape (K, n)) kept when every one within 1e-6 rad (max-norm)
    of an earlier kept one is dropped."""
    near = np.max(np.abs(qs[:, None, :] - qs[None, :, :]), axis=2) <= 1e-6  # (i, j): q_i close to q_j
    if not np.tril(near, -1).any():  # (the usual case) none is close to an earlier one: all are kept
        return list(range(len(qs)))
    kept: list[int] = []
    for i in range(len(qs)):
        if not near[i, kept].any():
            kept.append(i)
    return kept

