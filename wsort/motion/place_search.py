"""The search over release places of the best bound (:mod:`wsort.motion.best_bound`): branch and bound over
which place of its pad each object is released at, each part solved over the pick orders (a given list of
orders, or every order by Held-Karp), until the best part releases a pad's objects a cube's edge apart.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.motion.release_grid import Releases


@dataclass(frozen=True)
class Node:
    """A solution of the relaxed bound under some place masks: its value [s], order and each target's place."""

    value: float
    order: tuple[int, ...]
    places: dict[int, int]


class PlaceSearch:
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
            self._pairs[key] = self._least(self.each[(i, j)], i, masks)
        return self._pairs[key]

    def _last(self, i: int, masks: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        key = (i, masks[i].tobytes())
        if key not in self._lasts:
            self._lasts[key] = self._least(self.last[i], i, masks)
        return self._lasts[key]

    def _least(self, table: np.ndarray, i: int, masks: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """The least of ``table`` (axis 1: target ``i``'s release rows) over the rows at its allowed places,
        and the row of each."""
        rows = np.flatnonzero(masks[i][self.releases[i].place])
        sub = table[:, rows]
        return sub.min(axis=1), rows[sub.argmin(axis=1)]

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
        """The least chain over every allowed order (:func:`~wsort.motion.best_bound.best_bound`'s rules: an item after its push, a target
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
              after: dict[int, int] | None = None) -> Node | None:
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
        return Node(value, order, places)

    def _conflict(self, node: Node) -> tuple[int, int] | None:
        """Two targets of one pad that ``node`` releases closer than an edge, the one released first first."""
        done = [i for i in node.order if i in node.places]
        for a, i in enumerate(done):
            for j in done[a + 1:]:
                if self.pads[i] == self.pads[j] and not self.far[self.pads[i]][node.places[i], node.places[j]]:
                    return i, j
        return None

    def run(self, masks: list[np.ndarray], orders: Sequence[tuple[int, ...]] | None, max_nodes: int,
            n_items: int = 0, after: dict[int, int] | None = None) -> tuple[Node | None, float, bool]:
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


__all__ = ["Node", "PlaceSearch"]
