"""The best lower bound of a sorting task: the least bang-bang time over every choice of stops.

A run's own ``lower_bound_s`` is the bound of the stops its plan chose (grasp yaw, IK branch, pad slot, wrist
turn, pick order): a slower plan with worse stops would report a better ratio. This bound depends on the task
alone: the least, over every pick order, every grasp the tool allows (every yaw of the object's symmetry,
every IK branch and turn of the yaw joint), every free place on the pad and every yaw at the release, of

    sum over the moves between consecutive tool stops of the slowest joint's bang-bang time
    + the tool's actuation time at each stop,

from the first stop (the capture configuration) to the last release, the span of ``task_time_s``. Collisions
are ignored: it is a bound, not a plan. A place is free when no other object of the task is released there: two
objects of one pad are released at least a cube's edge apart (centre to centre; two squares of edge ``e`` whose
centres are closer than ``e`` overlap, at any yaws). Until 2026-12-25 the bound let every cube of a pad use its
best place, which no run can do: on random seeds 0-99, 84 scenes share a pad, and there it was 0.37 % below
this bound (median 0.35 %, at most 1.8 %). A sequential task (the next cube appears once the previous one has
left) has a viewing stop between a release and the next grasp: at the capture configuration, or at the best
of the viewing poses the loop may use (:mod:`wsort.motion.viewing`).

How it is minimised:

* grasps: :meth:`MotionPlanner.grasp_goals` (every IK branch x every yaw of the symmetry x every turn of the
  yaw joint inside its range);
* releases: the distinct IK branches over a grid of places ``RELEASE_PITCH`` apart covering the part of the
  pad where a cube lies wholly on it (:mod:`wsort.motion.release_grid`; a grid of half the pitch finds the
  same bound to 10^-4 s); the yaw at a release is free, and the yaw joint is the last, so it enters only its
  two moves. For a release ``r`` between grasps ``g`` and ``n`` with the other joints' bounds ``A`` (g -> r) and ``B`` (r -> n), the best
  yaw-joint value ``y`` minimises ``max(A, bb(|y - y_g|)) + max(B, bb(|y_n - y|))``: with ``D = |y_n - y_g|`` and
  ``d_A, d_B`` the distances the yaw joint covers within ``A`` and ``B``, the minimum is ``A + B`` when
  ``D <= d_A + d_B``, else ``min(A + bb(D - d_A), bb(D - d_B) + B)`` (``bb`` is concave in the distance, so the
  optimum of ``bb(t) + bb(D - t)`` over the remaining stretch lies at one of its ends);
* orders: dynamic programming over grasp candidates for every permutation of fewer than ``HELD_KARP_FROM``
  objects; from there up to ``MAX_EXACT``, over the sets of objects done and the last one (Held-Karp: the same
  least bound, ``2^k k^2`` chains instead of ``k!``); beyond, the greedy order's chain (``exact`` False: an
  estimate, no longer a bound);
* free places: branch and bound over the places (:class:`~wsort.motion.place_search.PlaceSearch`): where the
  best stops release two objects of one pad too close, the choices are split into the first one elsewhere, or
  there and the others an edge away, until the best stops release them apart (``BestBound.settled``).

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
from wsort.motion.place_search import PlaceSearch
from wsort.motion.planner import MotionPlanner
from wsort.motion.release_grid import Releases, release_places

MAX_CHAINS = 10_000  # order chains evaluated by the search over release places before it stops (then its bound is
# the least of the place choices still open: a bound still, its stops not yet an edge apart)
MAX_PARTS = 2000  # parts of the place choices solved at most (each evaluates every order)
MAX_EXACT = 7  # objects up to which every order is evaluated (beyond: the greedy order's bound, an upper estimate)
HELD_KARP_FROM = 5  # objects from which every order is evaluated by dynamic programming over the sets of objects
# done, not one order at a time (the same least bound; below, equal orders keep the permutations' first)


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
        settled: Whether the search over release places ended: the stops then release the objects of a pad at
            least an edge apart. Else (it stopped after ``MAX_CHAINS``) the bound is the least over the place
            choices it had not yet split, still a bound, and some of its releases overlap.
        release_xy: Where each target is released [m], in the targets' order (empty: no target).
    """

    seconds: float
    motion_s: float
    order: tuple[int, ...]
    exact: bool
    settled: bool = True
    release_xy: tuple[tuple[float, float], ...] = ()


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

    def via_each_release(self, G: np.ndarray, R: np.ndarray, N: np.ndarray) -> np.ndarray:
        """Bound [s] of g -> r -> n (the release's yaw joint free) for every grasp ``g`` in ``G`` (M, n), release
        ``r`` in ``R`` (K, n) and next stop ``n`` in ``N`` (L, n): shape (M, K, L)."""
        k, yj, v, a = self.keep, self.yj, self.v, self.a
        A = np.max(_bb(G[:, None, k] - R[None, :, k], v[k], a[k]), axis=2)  # (M, K)
        B = np.max(_bb(R[:, None, k] - N[None, :, k], v[k], a[k]), axis=2)  # (K, L)
        dA, dB = _reach(A, v[yj], a[yj]), _reach(B, v[yj], a[yj])
        D = np.abs(G[:, None, yj] - N[None, :, yj])  # (M, L)
        A3, B3 = A[:, :, None], B[None, :, :]  # (M, K, 1), (1, K, L)
        dA3, dB3, D3 = dA[:, :, None], dB[None, :, :], D[:, None, :]
        vy, ay = float(v[yj]), float(a[yj])
        over = np.minimum(A3 + _bb(np.maximum(D3 - dA3, 0.0), vy, ay), _bb(np.maximum(D3 - dB3, 0.0), vy, ay) + B3)
        return np.where(dA3 + dB3 >= D3, A3 + B3, over)  # (M, K, L)

    def via_release(self, G: np.ndarray, R: np.ndarray, N: np.ndarray) -> np.ndarray:
        """Least bound [s] of g -> r -> n over the releases ``R`` (K, n) (their yaw joint free), for every grasp
        ``g`` in ``G`` (M, n) and next stop ``n`` in ``N`` (L, n): shape (M, L)."""
        return self.via_each_release(G, R, N).min(axis=1)

    def each_last_release(self, G: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Bound [s] of g -> r (the yaw joint keeps still) per grasp in ``G`` and release in ``R``: shape (M, K)."""
        k = self.keep
        return np.max(_bb(G[:, None, k] - R[None, :, k], self.v[k], self.a[k]), axis=2)

    def last_release(self, G: np.ndarray, R: np.ndarray) -> np.ndarray:
        """Least bound [s] of g -> r (the yaw joint keeps still), per grasp in ``G``: shape (M,)."""
        return self.each_last_release(G, R).min(axis=1)


class _PairTables(dict[tuple[int, int], np.ndarray]):
    """The bounds [s] of target ``i``'s grasps x its pad's releases x target ``j``'s grasps, shape (M, K, L), per
    pair of targets ``(i, j)``, made when first asked for and kept (a greedy order of many targets asks for
    about half of the pairs, and keeps only its own). Other moves (to a push) are set in it."""

    def __init__(self, stops: _Stops, G: Sequence[np.ndarray], R: Sequence[Releases]) -> None:
        super().__init__()
        self._stops, self._G, self._R = stops, G, R

    def __missing__(self, key: tuple[int, int]) -> np.ndarray:
        i, j = key
        if i == j or not (0 <= i < len(self._G) and 0 <= j < len(self._G)):
            raise KeyError(key)
        table = self[key] = self._stops.via_each_release(self._G[i], self._R[i].q, self._G[j])
        return table


class BoundSolver:
    """:func:`best_bound` for one planner, remembering each pad's release candidates (they do not depend on
    where the arm is): the sorting loop asks it for the best order after every capture."""

    def __init__(self, planner: MotionPlanner) -> None:
        self.planner = planner
        self._releases: dict[str, Releases] = {}

    def releases(self, pad: str, q_ref: np.ndarray) -> Releases:
        if pad not in self._releases:
            self._releases[pad] = release_places(self.planner, pad, q_ref)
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
    if pushes and sequential:
        raise ValueError("a sequential task has no pushes in its bound")
    stops = _Stops(planner)
    G = [planner.grasp_goals(q_start, t.x, t.y, None, t.yaw) for t in targets]
    rel = {pad: (solver.releases(pad, q_start) if solver is not None else release_places(planner, pad, q_start))
           for pad in {t.pad for t in targets}}
    R = [rel[t.pad] for t in targets]
    start = [stops.move(q_start[None, :], g)[0] for g in G]  # (|G_i|,)
    last = [stops.each_last_release(g, r.q) for g, r in zip(G, R, strict=True)]  # (|G_i|, K)
    each: dict[tuple[int, int], np.ndarray] = _PairTables(stops, G, R)  # i's grasps x its releases x the next stops
    fixed: dict[tuple[int, int], np.ndarray] = {}  # from a push (no release): its grasps x the next item's
    if sequential:
        view = np.atleast_2d(q_view)  # (k, n)
        to_view = [stops.via_each_release(g, r.q, view) for g, r in zip(G, R, strict=True)]  # (|G_i|, K, k)
        from_view = [stops.move(view, g) for g in G]  # (k, |G_j|)
        for i in range(n - 1):  # the objects appear in their order
            each[(i, i + 1)] = np.min(to_view[i][:, :, :, None] + from_view[i + 1][None, None, :, :], axis=2)
    # (else: target to target, each table made when the search first asks for it)
    n_items = n + len(pushes)
    after: dict[int, int] = {}  # item -> the push that must come before it
    for k, push in enumerate(pushes):
        P = np.asarray(push.stops, dtype=float)
        inner = float(sum(np.max(_bb(b - a, stops.v, stops.a)) for a, b in itertools.pairwise(P)))
        e, x = P[:1], P[-1:]
        start.append(stops.move(q_start[None, :], e)[0])
        for i in range(n):
            each[(i, n + k)] = stops.via_each_release(G[i], R[i].q, e)
            fixed[(n + k, i)] = inner + stops.move(x, G[i])
        for j, other in enumerate(pushes):
            if j != k:
                fixed[(n + k, n + j)] = inner + stops.move(x, np.asarray(other.stops, dtype=float)[:1])
        after[push.target] = n + k
        if k:
            after[n + k] = n + k - 1
    search = PlaceSearch(start, each, fixed, last, R, [t.pad for t in targets], planner.cell.cube.edge)
    masks = [np.ones(len(r.xy), dtype=bool) for r in R]

    def allowed(order: Sequence[int]) -> bool:
        at = {item: pos for pos, item in enumerate(order)}
        return order[-1] < n and all(at[b] < at[a] for a, b in after.items())

    exact = n_items <= MAX_EXACT
    if sequential:  # the objects appear one at a time, in their order
        orders: list[tuple[int, ...]] | None = [tuple(range(n))]
        exact = True
    elif exact and n_items <= HELD_KARP_FROM - 1:
        orders = [o for o in itertools.permutations(range(n_items)) if allowed(o)]
    elif exact:  # every order, by dynamic programming over the sets of items done
        orders = None
    else:  # greedy by the cheapest next grasp, then its chain's bound (an estimate, no longer a bound)
        left, seq, cost = set(range(n_items)), [], None
        while left:
            ready = [j for j in left if after.get(j) not in left and (j < n or len(left) > 1)]

            reached = {j: start[j] if cost is None else np.min(cost[:, None] + search.pair(seq[-1], j, masks)[0], axis=0)
                       for j in ready}
            nxt = min(ready, key=lambda j: float(np.min(reached[j])))
            cost = reached[nxt]
            seq.append(nxt)
            left.discard(nxt)
        orders = [tuple(seq)]
        for m in set(each) - set(itertools.pairwise(seq)):  # the tables of the moves the order does not make
            del each[m]
    work = n_items * 2 ** n_items if orders is None else len(orders)  # chain steps per part, about
    node, motion, settled = search.run(masks, orders, min(MAX_PARTS, max(1, MAX_CHAINS // work)), n_items, after)
    if node is None:
        raise UnreachableError("the pads", f"no {n} places, an edge apart, for the task's objects")
    release_xy = tuple((float(R[i].xy[p][0]), float(R[i].xy[p][1])) for i, p in sorted(node.places.items()))
    return BestBound(motion + 2 * n * act, motion, node.order, exact, settled, release_xy)


__all__ = ["HELD_KARP_FROM", "MAX_CHAINS", "MAX_EXACT", "MAX_PARTS", "BestBound", "BoundSolver", "PushStops", "Target",
           "best_bound"]
