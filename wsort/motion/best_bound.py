"""The best lower bound of a sorting task: the least bang-bang time over every choice of stops.

A run's own ``lower_bound_s`` is the bound of the stops its plan chose (grasp yaw, IK branch, pad slot, wrist
turn, pick order): a slower plan with worse stops would report a better ratio. This bound depends on the task
alone: the least, over every pick order, every grasp the tool allows (every yaw of the object's symmetry,
every IK branch and turn of the yaw joint), every place on the pad and every yaw at the release, of

    sum over the moves between consecutive tool stops of the slowest joint's bang-bang time
    + the tool's actuation time at each stop,

from the first stop (the capture configuration) to the last release, the span of ``task_time_s``. Collisions
are ignored: it is a bound, not a plan. A sequential task (the next cube appears once the previous one has
left) has a viewing stop between a release and the next grasp: at the capture configuration, or at the best
of the viewing poses the loop may use (:mod:`wsort.motion.viewing`).

How it is minimised:

* grasps: :meth:`MotionPlanner.grasp_goals` (every IK branch x every yaw of the symmetry x every turn of the
  yaw joint inside its range);
* releases: the distinct IK branches over a grid of ``RELEASE_GRID`` x ``RELEASE_GRID`` places covering the
  part of the pad where a cube lies wholly on it (the bound relaxes two cubes' exclusive use of one place);
  the yaw at a release is free, and the yaw joint is the last, so it enters only its two moves. For a release
  ``r`` between grasps ``g`` and ``n`` with the other joints' bounds ``A`` (g -> r) and ``B`` (r -> n), the best
  yaw-joint value ``y`` minimises ``max(A, bb(|y - y_g|)) + max(B, bb(|y_n - y|))``: with ``D = |y_n - y_g|`` and
  ``d_A, d_B`` the distances the yaw joint covers within ``A`` and ``B``, the minimum is ``A + B`` when
  ``D <= d_A + d_B``, else ``min(A + bb(D - d_A), bb(D - d_B) + B)`` (``bb`` is concave in the distance, so the
  optimum of ``bb(t) + bb(D - t)`` over the remaining stretch lies at one of its ends);
* orders: dynamic programming over grasp candidates for every permutation of up to ``MAX_EXACT`` objects.

Singulation pushes (:mod:`wsort.motion.push`). A run that had to push cubes apart did a task that the cubes as
placed did not show: when ``pushes`` are given, each is a fixed chain of three stops, as the run made them —
the pre-push pose, the stroke's end, and the capture configuration, where the camera must see where the
cube went before it can be picked (no tool actuation: the fingers stay open). The bound does not choose the
pushes: any other push that would have worked is not considered, so with pushes it is the best bound of the
task the run performed, not of the task as placed (the bound without them, which relaxes the collisions that
made the push necessary, is lower still). It is the least over every order of the picks and the pushes in
which the pushes keep their order and each pushed object is picked after its push, from where the push left
it (the caller gives that target there).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.errors import UnreachableError
from wsort.motion.limits import lower_bound_matrix
from wsort.motion.planner import MotionPlanner

RELEASE_GRID = 5  # places per axis on a pad where releases are considered
MAX_EXACT = 7  # objects up to which every order is evaluated (beyond: the greedy order's bound, an upper estimate)


@dataclass(frozen=True)
class Target:
    """An object of the task: where it lies and where it goes.

    Attributes:
        x, y: Its position on the table [m].
        yaw: Its yaw [rad].
        pad: The pad it must go to.
    """

    x: float
    y: float
    yaw: float
    pad: str


@dataclass(frozen=True)
class PushStops:
    """A singulation push as the bound sees it: fixed stops, and the object it moved.

    Attributes:
        stops: The arm's configurations [rad] at its stops, in order, shape (k, n): the pre-push pose, the end
            of the stroke, the capture configuration after it.
        target: Index (into the bound's targets) of the object it moved: picked only after it.
    """

    stops: np.ndarray
    target: int


@dataclass(frozen=True)
class BestBound:
    """The best lower bound and the stops that reach it.

    Attributes:
        seconds: Motion bound plus actuation [s].
        motion_s: The moves' part [s].
        order: Indices of the targets in the best order.
        exact: Whether every order was evaluated.
    """

    seconds: float
    motion_s: float
    order: tuple[int, ...]
    exact: bool


def _bb(d: np.ndarray, v: np.ndarray | float, a: np.ndarray | float) -> np.ndarray:
    """Bang-bang time [s] per joint of distances ``d`` [rad] (any shape, joints last)."""
    d = np.abs(d)
    return np.where(d <= v * v / a, 2.0 * np.sqrt(d / a), d / v + v / a)


def _reach(t: np.ndarray, v: float, a: float) -> np.ndarray:
    """The distance [rad] one joint covers rest to rest in time ``t`` [s] (the inverse of bang-bang)."""
    t = np.maximum(t, 0.0)
    tri = a * t * t / 4.0
    return np.where(t <= 2.0 * v / a, tri, v * (t - v / a))


class _Stops:
    """Bang-bang costs between candidate stops, the release's yaw joint chosen as well as it can be."""

    def __init__(self, planner: MotionPlanner) -> None:
        self.v, self.a = planner.vmax, planner.amax
        self.yj = planner.facts.yaw_joint
        self.keep = np.ones(len(self.v), dtype=bool)
        self.keep[self.yj] = False

    def move(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Bound [s] between every row of ``A`` (M, n) and every row of ``B`` (K, n): shape (M, K)."""
        return lower_bound_matrix(A, B, self.v, self.a)

    def via_release(self, G: np.ndarray, R: np.ndarray, N: np.ndarray) -> np.ndarray:
        """Least bound [s] of g -> r -> n over the releases ``R`` (K, n) (their yaw joint free), for every grasp
        ``g`` in ``G`` (M, n) and next stop ``n`` in ``N`` (L, n): shape (M, L)."""
        k, yj, v, a = self.keep, self.yj, self.v, self.a
        A = np.max(_bb(G[:, None, k] - R[None, :, k], v[k], a[k]), axis=2)  # (M, K)
        B = np.max(_bb(R[:, None, k] - N[None, :, k], v[k], a[k]), axis=2)  # (K, L)
        dA, dB = _reach(A, v[yj], a[yj]), _reach(B, v[yj], a[yj])
        D = np.abs(G[:, None, yj] - N[None, :, yj])  # (M, L)
        A3, B3 = A[:, :, None], B[None, :, :]  # (M, K, 1), (1, K, L)
        dA3, dB3, D3 = dA[:, :, None], dB[None, :, :], D[:, None, :]
        vy, ay = float(v[yj]), float(a[yj])
        over = np.minimum(A3 + _bb(np.maximum(D3 - dA3, 0.0), vy, ay), _bb(np.maximum(D3 - dB3, 0.0), vy, ay) + B3)
        cost = np.where(dA3 + dB3 >= D3, A3 + B3, over)  # (M, K, L)
        return cost.min(axis=1)

    def last_release(self, G: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Least bound [s] of g -> r (the yaw joint keeps still), per grasp in ``G``: shape (M,)."""
        k = self.keep
        return np.max(_bb(G[:, None, k] - R[None, :, k], self.v[k], self.a[k]), axis=2).min(axis=1)


def release_candidates(planner: MotionPlanner, pad: str, q_ref: np.ndarray) -> np.ndarray:
    """Distinct release configurations (IK branches; yaw joint as solved) over a grid of the place ``pad`` (a pad's
    colour or another of the planner's places), (K, n)."""
    cell = planner.cell
    area = planner.places[pad]
    half = cell.cube.edge / 2
    xs = np.linspace(area.x[0] + half, area.x[1] - half, RELEASE_GRID)
    ys = np.linspace(area.y[0] + half, area.y[1] - half, RELEASE_GRID)
    rows = []
    for x in xs:
        for y in ys:
            try:
                rows.append(planner.release_goals(q_ref, float(x), float(y)))
            except UnreachableError:
                continue
    if not rows:
        raise UnreachableError(f"the {pad} pad", "no place on it inside the joint limits")
    R = np.concatenate(rows)
    keep = np.ones(R.shape[1], dtype=bool)
    keep[planner.facts.yaw_joint] = False
    _, idx = np.unique(np.round(R[:, keep], 6), axis=0, return_index=True)
    return R[np.sort(idx)]


class BoundSolver:
    """:func:`best_bound` for one planner, remembering each pad's release candidates (they do not depend on
    where the arm is): the sorting loop asks it for the best order after every capture."""

    def __init__(self, planner: MotionPlanner) -> None:
        self.planner = planner
        self._releases: dict[str, np.ndarray] = {}

    def releases(self, pad: str, q_ref: np.ndarray) -> np.ndarray:
        if pad not in self._releases:
            self._releases[pad] = release_candidates(self.planner, pad, q_ref)
        return self._releases[pad]

    def best(self, q_start: np.ndarray, targets: Sequence[Target], sequential: bool = False,
             q_view: np.ndarray | None = None, pushes: Sequence[PushStops] = ()) -> BestBound:
        """See :func:`best_bound`."""
        return best_bound(self.planner, q_start, targets, sequential, q_view, self, pushes)


def best_bound(planner: MotionPlanner, q_start: np.ndarray, targets: Sequence[Target], sequential: bool = False,
               q_view: np.ndarray | None = None, solver: BoundSolver | None = None,
               pushes: Sequence[PushStops] = ()) -> BestBound:
    """The best lower bound of picking every target and releasing it on its pad (see the module docstring).

    Args:
        planner: The robot's planner (its limits, tool and goals).
        q_start: The configuration of the first stop [rad] (the capture configuration).
        targets: The objects, as they lie at the start (sequential: as each appears).
        sequential: The targets appear one at a time, in their order, seen from ``q_view``: a viewing stop
            there between each release and the next grasp.
        q_view: The viewing configuration, shape (n,), or every one the task may use, shape (k, n): the bound
            takes the best of them between each release and the next grasp (default ``q_start``).
        solver: Remembers the pads' release candidates between calls (default: none).
        pushes: Singulation pushes the run made (see the module docstring; not with ``sequential``). The
            returned order then numbers them after the targets: push ``k`` is ``len(targets) + k``.

    Raises:
        UnreachableError: A target or a pad cannot be reached at all.
    """
    q_start = np.asarray(q_start, dtype=float)
    q_view = q_start if q_view is None else np.asarray(q_view, dtype=float)
    n = len(targets)
    act = planner.cell.tool.actuation_time
    if n == 0:
        return BestBound(0.0, 0.0, (), True)
    stops = _Stops(planner)
    G = [planner.grasp_goals(q_start, t.x, t.y, None, t.yaw) for t in targets]
    R = {pad: (solver.releases(pad, q_start) if solver is not None else release_candidates(planner, pad, q_start))
         for pad in {t.pad for t in targets}}
    start = [stops.move(q_start[None, :], g)[0] for g in G]  # (|G_i|,)
    last = [stops.last_release(g, R[t.pad]) for g, t in zip(G, targets, strict=True)]
    if sequential:
        view = np.atleast_2d(q_view)  # (k, n)
        to_view = [stops.via_release(g, R[t.pad], view) for g, t in zip(G, targets, strict=True)]  # (|G_i|, k)
        from_view = [stops.move(view, g) for g in G]  # (k, |G_j|)
        pair = {(i, j): np.min(to_view[i][:, :, None] + from_view[j][None, :, :], axis=1)
                for i in range(n) for j in range(n) if i != j}
    else:
        pair = {(i, j): stops.via_release(G[i], R[targets[i].pad], G[j]) for i in range(n) for j in range(n) if i != j}
    if pushes and sequential:
        raise ValueError("a sequential task has no pushes in its bound")
    n_items = n + len(pushes)
    after: dict[int, int] = {}  # item -> the push that must come before it
    for k, push in enumerate(pushes):
        P = np.asarray(push.stops, dtype=float)
        inner = float(sum(np.max(_bb(b - a, stops.v, stops.a)) for a, b in itertools.pairwise(P)))
        e, x = P[:1], P[-1:]
        start.append(stops.move(q_start[None, :], e)[0])
        for i in range(n):
            pair[(i, n + k)] = stops.via_release(G[i], R[targets[i].pad], e)
            pair[(n + k, i)] = inner + stops.move(x, G[i])
        for j, other in enumerate(pushes):
            if j != k:
                pair[(n + k, n + j)] = inner + stops.move(x, np.asarray(other.stops, dtype=float)[:1])
        after[push.target] = n + k
        if k:
            after[n + k] = n + k - 1

    def chain(order: Sequence[int]) -> float:
        cost = start[order[0]]
        for i, j in itertools.pairwise(order):
            cost = np.min(cost[:, None] + pair[(i, j)], axis=0)
        return float(np.min(cost + last[order[-1]]))

    def allowed(order: Sequence[int]) -> bool:
        at = {item: pos for pos, item in enumerate(order)}
        return order[-1] < n and all(at[b] < at[a] for a, b in after.items())

    exact = n_items <= MAX_EXACT
    if sequential:  # the objects appear one at a time, in their order
        order: tuple[int, ...] = tuple(range(n))
        exact = True
    elif exact:
        order = min((o for o in itertools.permutations(range(n_items)) if allowed(o)), key=chain)
    else:  # greedy by the cheapest next grasp, then its chain's bound (an estimate, no longer a bound)
        left, seq, cost = set(range(n_items)), [], None
        while left:
            ready = [j for j in left if after.get(j) not in left and (j < n or len(left) > 1)]
            nxt = min(ready, key=lambda j: float(np.min(start[j])) if cost is None else float(
                np.min(cost[:, None] + pair[(seq[-1], j)])))
            cost = start[nxt] if cost is None else np.min(cost[:, None] + pair[(seq[-1], nxt)], axis=0)
            seq.append(nxt)
            left.discard(nxt)
        order = tuple(seq)
    motion = chain(order)
    return BestBound(motion + 2 * n * act, motion, tuple(order), exact)


__all__ = ["MAX_EXACT", "RELEASE_GRID", "BestBound", "BoundSolver", "PushStops", "Target", "best_bound",
           "release_candidates"]
