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
  pad where a cube lies wholly on it (a cube's edge is a whole number of steps; a grid of half the pitch
  finds the same bound to 10^-4 s); the yaw at a release is free, and the yaw joint is the last, so it enters
  only its two moves. For a release ``r`` between grasps ``g`` and ``n`` with the other joints' bounds ``A`` (g -> r) and ``B`` (r -> n), the best
  yaw-joint value ``y`` minimises ``max(A, bb(|y - y_g|)) + max(B, bb(|y_n - y|))``: with ``D = |y_n - y_g|`` and
  ``d_A, d_B`` the distances the yaw joint covers within ``A`` and ``B``, the minimum is ``A + B`` when
  ``D <= d_A + d_B``, else ``min(A + bb(D - d_A), bb(D - d_B) + B)`` (``bb`` is concave in the distance, so the
  optimum of ``bb(t) + bb(D - t)`` over the remaining stretch lies at one of its ends);
* orders: dynamic programming over grasp candidates for every permutation of fewer than ``HELD_KARP_FROM``
  objects; from there up to ``MAX_EXACT``, over the sets of objects done and the last one (Held-Karp: the same
  least bound, ``2^k k^2`` chains instead of ``k!``); beyond, the greedy order's chain (``exact`` False: an
  estimate, no longer a bound);
* free places: branch and bound over the places (:class:`_PlaceSearch`): where the best stops release two
  objects of one pad too close, the choices are split into the first one elsewhere, or there and the others
  an edge away, until the best stops release them apart (``BestBound.settled``).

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

import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.errors import UnreachableError
from wsort.motion.limits import lower_bound_matrix
from wsort.motion.planner import MotionPlanner

RELEASE_PITCH = 0.005  # [m] greatest distance between neighbouring places of a pad's grid of releases
MAX_CHAINS = 10_000  # order chains evaluated by the search over release places before it stops (then its bound is
# the least of the place choices still open: a bound still, its stops not yet an edge apart)
MAX_PARTS = 2000  # parts of the place choices solved at most (each evaluates every order)
RELEASE_MEMO = 64  # pads' release grids remembered per process (release_places)
_release_memo: dict[tuple[object, ...], Releases] = {}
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


@dataclass(frozen=True)
class Releases:
    """The release configurations of one place (a pad), over a grid of places on it.

    Attributes:
        q: Release configurations [rad] (distinct IK branches of each place; yaw joint as solved), shape (K, n).
        place: The place of each row of ``q``: an index into ``xy``, shape (K,).
        xy: The grid's places [m] in the cell frame (where the released object's centre is), shape (P, 2).
    """

    q: np.ndarray
    place: np.ndarray
    xy: np.ndarray


def release_places(planner: MotionPlanner, pad: str, q_ref: np.ndarray) -> Releases:
    """The release configurations over a grid of the place ``pad`` (a pad's colour or another of the planner's
    places): its places ``RELEASE_PITCH`` apart or closer, from edge to edge of the part of the pad where a cube
    lies wholly on it (a cube's edge is a whole number of steps when it is a multiple of the pitch).

    They depend on the robot, the release height, the place's area and, for a redundant arm, the IK's start
    ``q_ref``, and nothing else: they are remembered per process for those (``RELEASE_MEMO`` of them), so the
    sorting loop's order and the run's score, and the runs of one process, solve a pad's grid once."""
    area = planner.places[pad]
    q_ref = np.asarray(q_ref, dtype=float)
    key = (planner.cell.robot, round(planner.z_release, 9), tuple(area.x), tuple(area.y), planner.cell.cube.edge,
           RELEASE_PITCH, np.round(q_ref, 9).tobytes())
    if key in _release_memo:
        return _release_memo[key]
    half = planner.cell.cube.edge / 2
    axes = []
    for lo, hi in (area.x, area.y):
        span = max(hi - lo - 2 * half, 0.0)
        axes.append(np.linspace(lo + half, hi - half, int(math.ceil(span / RELEASE_PITCH - 1e-9)) + 1))
    keep = np.ones(len(planner.vmax), dtype=bool)
    keep[planner.facts.yaw_joint] = False
    rows: list[np.ndarray] = []
    places: list[np.ndarray] = []
    xy: list[tuple[float, float]] = []
    for x in axes[0]:
        for y in axes[1]:
            try:
                R = planner.release_goals(q_ref, float(x), float(y))
            except UnreachableError:
                continue
            _, idx = np.unique(np.round(R[:, keep], 6), axis=0, return_index=True)
            rows.append(R[np.sort(idx)])
            places.append(np.full(len(idx), len(xy)))
            xy.append((float(x), float(y)))
    if not rows:
        raise UnreachableError(f"the {pad} pad", "no place on it inside the joint limits")
    out = Releases(np.concatenate(rows), np.concatenate(places), np.array(xy))
    for a in (out.q, out.place, out.xy):
        a.flags.writeable = False  # shared by every caller
    if len(_release_memo) >= RELEASE_MEMO:
        _release_memo.pop(next(iter(_release_memo)))
    _release_memo[key] = out
    return out


def release_candidates(planner: MotionPlanner, pad: str, q_ref: np.ndarray) -> np.ndarray:
    """The release configurations of :func:`release_places` alone, (K, n)."""
    return release_places(planner, pad, q_ref).q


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
    each: dict[tuple[int, int], np.ndarray] = {}  # target i's grasps x its releases x the next item's first stops
    fixed: dict[tuple[int, int], np.ndarray] = {}  # from a push (no release): its grasps x the next item's
    if sequential:
        view = np.atleast_2d(q_view)  # (k, n)
        to_view = [stops.via_each_release(g, r.q, view) for g, r in zip(G, R, strict=True)]  # (|G_i|, K, k)
        from_view = [stops.move(view, g) for g in G]  # (k, |G_j|)
        for i in range(n - 1):  # the objects appear in their order
            each[(i, i + 1)] = np.min(to_view[i][:, :, :, None] + from_view[i + 1][None, None, :, :], axis=2)
    else:
        each.update({(i, j): stops.via_each_release(G[i], R[i].q, G[j]) for i in range(n) for j in range(n) if i != j})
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
    search = _PlaceSearch(start, each, fixed, last, R, [t.pad for t in targets], planner.cell.cube.edge)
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
    work = n_items * 2 ** n_items if orders is None else len(orders)  # chain steps per part, about
    node, motion, settled = search.run(masks, orders, min(MAX_PARTS, max(1, MAX_CHAINS // work)), n_items, after)
    if node is None:
        raise UnreachableError("the pads", f"no {n} places, an edge apart, for the task's objects")
    release_xy = tuple((float(R[i].xy[p][0]), float(R[i].xy[p][1])) for i, p in sorted(node.places.items()))
    return BestBound(motion + 2 * n * act, motion, node.order, exact, settled, release_xy)


@dataclass(frozen=True)
class _Node:
    """A solution of the relaxed bound under some place masks: its value [s], order and each target's place."""

    value: float
    order: tuple[int, ...]
    places: dict[int, int]


class _PlaceSearch:
    """The best bound with every object of a pad at its own place: branch and bound over the release places.

    The relaxed bound (each target's release anywhere on its pad's grid) is a chain over the order's grasps
    (:meth:`solve`). Where two targets of one pad release closer than a cube's edge (their footprints would
    overlap: two squares of edge ``e`` whose centres are closer than ``e`` overlap), the set of place choices is
    split in two (:meth:`run`): the first target elsewhere than its place, or the first target there and every
    other target of its pad at least an edge away from it. Both parts exclude the relaxed solution and together
    hold every choice in which no two places are too close, so best-first over the parts ends at the least
    bound of such choices; a part's relaxed bound is never below its parent's.
    """

    def __init__(self, start: list[np.ndarray], each: dict[tuple[int, int], np.ndarray],
                 fixed: dict[tuple[int, int], np.ndarray], last: list[np.ndarray], releases: list[Releases],
                 pads: list[str], edge: float) -> None:
        self.start, self.each, self.fixed, self.last = start, each, fixed, last
        self.releases, self.pads = releases, pads
        self.far = {pad: _far_apart(rel.xy, edge) for pad, rel in zip(pads, releases, strict=True)}
        self._pairs: dict[tuple[int, int, bytes], tuple[np.ndarray, np.ndarray]] = {}
        self._lasts: dict[tuple[int, bytes], tuple[np.ndarray, np.ndarray]] = {}

    def pair(self, i: int, j: int, masks: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray | None]:
        """The least bound (M, L) from item ``i``'s grasps to item ``j``'s over ``i``'s allowed releases, and the
        release row of each (``None`` for a push, which releases nothing)."""
        if (i, j) in self.fixed:
            return self.fixed[(i, j)], None
        key = (i, j, masks[i].tobytes())
        if key not in self._pairs:
            rows = np.flatnonzero(masks[i][self.releases[i].place])
            sub = self.each[(i, j)][:, rows, :]
            self._pairs[key] = (sub.min(axis=1), rows[sub.argmin(axis=1)])
        return self._pairs[key]

    def _last(self, i: int, masks: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        key = (i, masks[i].tobytes())
        if key not in self._lasts:
            rows = np.flatnonzero(masks[i][self.releases[i].place])
            sub = self.last[i][:, rows]
            self._lasts[key] = (sub.min(axis=1), rows[sub.argmin(axis=1)])
        return self._lasts[key]

    def _tables(self, masks: Sequence[np.ndarray], moves: Sequence[tuple[int, int]], ends: Sequence[int]
                ) -> tuple[dict[tuple[int, int], np.ndarray], dict[int, np.ndarray]]:
        """The least bounds between the items' stops under ``masks``: of each of ``moves``, (M, L), and of the
        last release of each of ``ends``, (M,)."""
        return {m: self.pair(*m, masks)[0] for m in moves}, {i: self._last(i, masks)[0] for i in ends}

    @staticmethod
    def chain(order: Sequence[int], start: list[np.ndarray], pairs: dict[tuple[int, int], np.ndarray],
              lasts: dict[int, np.ndarray]) -> float:
        """The relaxed bound [s] of the moves in ``order`` (the tables of :meth:`_tables`)."""
        cost = start[order[0]]
        for m in itertools.pairwise(order):
            cost = np.min(cost[:, None] + pairs[m], axis=0)
        return float(np.min(cost + lasts[order[-1]]))

    def _best_of(self, orders: Sequence[tuple[int, ...]], masks: Sequence[np.ndarray]
                 ) -> tuple[float, tuple[int, ...], list[int]]:
        """The least chain over ``orders`` (the first of equal ones): its bound [s], order and grasp per item."""
        moves = {m for o in orders for m in itertools.pairwise(o)}
        pairs, lasts = self._tables(masks, sorted(moves), sorted({o[-1] for o in orders}))
        order = min(orders, key=lambda o: self.chain(o, self.start, pairs, lasts))
        costs, args = [self.start[order[0]]], []
        for m in itertools.pairwise(order):
            total = costs[-1][:, None] + pairs[m]
            args.append(total.argmin(axis=0))
            costs.append(total.min(axis=0))
        final = costs[-1] + lasts[order[-1]]
        grasp = [int(final.argmin())]
        for a in reversed(args):
            grasp.insert(0, int(a[grasp[0]]))
        return float(final.min()), tuple(order), grasp

    def _held_karp(self, masks: Sequence[np.ndarray], n_items: int, after: dict[int, int]
                   ) -> tuple[float, tuple[int, ...], list[int]]:
        """The least chain over every allowed order (:func:`best_bound`'s rules: an item after its push, a target
        last) by dynamic programming over the sets of items done: its bound [s], order and grasp per item."""
        n = len(self.releases)
        moves = [(i, j) for i in range(n_items) for j in range(n_items) if i != j]
        pairs, lasts = self._tables(masks, moves, range(n))
        cost: dict[tuple[int, int], np.ndarray] = {}  # (set done, last item) -> least bound per grasp of that item
        back: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}  # -> the item and grasp before, per grasp
        for j in range(n_items):
            if j not in after:
                cost[(1 << j, j)] = self.start[j]
        for done in range(1, 1 << n_items):
            for j in range(n_items):
                here = cost.get((done, j))
                if here is None:
                    continue
                for k in range(n_items):
                    if done >> k & 1 or (k in after and not done >> after[k] & 1):
                        continue
                    total = here[:, None] + pairs[(j, k)]
                    best, arg = total.min(axis=0), total.argmin(axis=0)
                    key = (done | 1 << k, k)
                    if key not in cost:
                        cost[key], back[key] = best, (np.full(len(best), j), arg)
                    else:
                        better = best < cost[key]
                        cost[key] = np.where(better, best, cost[key])
                        prev_item, prev_grasp = back[key]
                        back[key] = (np.where(better, j, prev_item), np.where(better, arg, prev_grasp))
        full = (1 << n_items) - 1
        ends = [(float(np.min(cost[(full, j)] + lasts[j])), j) for j in range(n) if (full, j) in cost]
        value, j = min(ends)
        g = int(np.argmin(cost[(full, j)] + lasts[j]))
        order, grasp, done = [j], [g], full
        while (done, j) in back:
            prev, arg = back[(done, j)]
            done, j, g = done & ~(1 << j), int(prev[g]), int(arg[g])
            order.insert(0, j)
            grasp.insert(0, g)
        return value, tuple(order), grasp

    def solve(self, masks: Sequence[np.ndarray], orders: Sequence[tuple[int, ...]] | None, n_items: int = 0,
              after: dict[int, int] | None = None) -> _Node | None:
        """The relaxed bound's best order under ``masks`` (over ``orders``, or with ``None`` every allowed order
        of ``n_items`` by :meth:`_held_karp`) and the place of each target there (``None``: some target has no
        place left)."""
        n = len(self.releases)
        if any(not m.any() for m in masks[:n]):
            return None
        if orders is None:
            value, order, grasp = self._held_karp(masks, n_items, after or {})
        else:
            value, order, grasp = self._best_of(orders, masks)
        places = {order[-1]: int(self.releases[order[-1]].place[self._last(order[-1], masks)[1][grasp[-1]]])}
        for k, (i, j) in enumerate(itertools.pairwise(order)):
            rows = self.pair(i, j, masks)[1]
            if rows is not None:
                places[i] = int(self.releases[i].place[rows[grasp[k], grasp[k + 1]]])
        return _Node(value, order, places)

    def _conflict(self, node: _Node) -> tuple[int, int] | None:
        """Two targets of one pad that ``node`` releases closer than an edge, the one released first first."""
        done = [i for i in node.order if i in node.places]
        for a, i in enumerate(done):
            for j in done[a + 1:]:
                if self.pads[i] == self.pads[j] and not self.far[self.pads[i]][node.places[i], node.places[j]]:
                    return i, j
        return None

    def run(self, masks: list[np.ndarray], orders: Sequence[tuple[int, ...]] | None, max_nodes: int,
            n_items: int = 0, after: dict[int, int] | None = None) -> tuple[_Node | None, float, bool]:
        """Best-first over parts of the place choices: the best node with no two places too close, the bound
        [s], and whether the search ended (else, after ``max_nodes`` parts, the bound is the least of the
        parts still open, which is still a bound, and the node is that part's relaxed solution)."""
        root = self.solve(masks, orders, n_items, after)
        if root is None:
            return None, math.inf, True
        heap = [(root.value, 0, masks, root)]
        count = itertools.count(1)
        solved = 1
        while heap:
            value, _k, m, node = heapq.heappop(heap)
            clash = self._conflict(node)
            if clash is None:
                return node, value, True
            if solved >= max_nodes:
                return node, value, False
            i, _j = clash
            p = node.places[i]
            away = [mm.copy() for mm in m]
            away[i][p] = False
            here = [mm.copy() for mm in m]
            here[i] = np.zeros_like(m[i])
            here[i][p] = True
            for k in range(len(self.releases)):
                if k != i and self.pads[k] == self.pads[i]:
                    here[k] = here[k] & self.far[self.pads[i]][p]
            for part in (away, here):
                child = self.solve(part, orders, n_items, after)
                solved += 1
                if child is not None:
                    heapq.heappush(heap, (child.value, next(count), part, child))
        return None, math.inf, True


def _far_apart(xy: np.ndarray, edge: float) -> np.ndarray:
    """(P, P): whether two places are at least ``edge`` apart (two cubes released there do not overlap)."""
    d = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2)
    return d >= edge - 1e-9


__all__ = ["MAX_EXACT", "RELEASE_PITCH", "BestBound", "BoundSolver", "PushStops", "Releases", "Target", "best_bound",
           "release_candidates", "release_places"]
