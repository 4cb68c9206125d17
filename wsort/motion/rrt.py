"""RRT-Connect in joint space: the planner's last resort when every structured detour collides.

Two trees grow from the start and the goal; each iteration extends one toward a random sample (a step of
at most ``RRT_STEP`` rad, max-norm) and then greedily connects the other to the new node; the trees swap
roles every iteration (Kuffner & LaValle, 2000). Edges are checked by collision at a joint spacing of
``EDGE_STEP``; the result is shortcut and re-checked densely by the caller before it is used.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from wsort.motion.constants import RRT_MAX_ITERATIONS, RRT_STEP

EDGE_STEP = 0.02  # [rad] max-norm spacing of collision checks along an RRT edge


def rrt_connect(q_start: np.ndarray, q_goal: np.ndarray, in_collision: Callable[[np.ndarray], bool],
                lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator,
                max_iterations: int = RRT_MAX_ITERATIONS, step: float = RRT_STEP) -> list[np.ndarray] | None:
    """A collision-free joint path from ``q_start`` to ``q_goal`` [rad], or ``None`` after ``max_iterations``.

    Args:
        q_start, q_goal: shape (n,), both collision-free.
        in_collision: Configuration -> collides?
        lower, upper: Joint limits [rad], shape (n,).
        rng: Random generator (seeded by the caller, so plans are reproducible).

    Returns:
        Waypoints from start to goal.
    """
    if in_collision(q_start) or in_collision(q_goal):
        return None

    def edge_free(a: np.ndarray, b: np.ndarray) -> bool:
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / EDGE_STEP)))
        return not any(in_collision(a + (b - a) * k / n) for k in range(1, n + 1))

    def extend(nodes: list[np.ndarray], parents: list[int], target: np.ndarray) -> tuple[int, bool]:
        """Step the nearest node toward ``target``; returns (new index or -1, reached)."""
        d = np.array([np.max(np.abs(target - q)) for q in nodes])
        i = int(np.argmin(d))
        delta = target - nodes[i]
        reached = d[i] <= step
        q_new = target.copy() if reached else nodes[i] + delta * (step / d[i])
        if not edge_free(nodes[i], q_new):
            return -1, False
        nodes.append(q_new)
        parents.append(i)
        return len(nodes) - 1, reached

    trees = [([q_start.copy()], [-1]), ([q_goal.copy()], [-1])]
    for it in range(max_iterations):
        a, b = trees[it % 2], trees[(it + 1) % 2]
        sample = rng.uniform(lower, upper)
        ia, _ = extend(a[0], a[1], sample)
        if ia < 0:
            continue
        while True:  # connect b greedily to the new node
            ib, reached = extend(b[0], b[1], a[0][ia])
            if ib < 0:
                break
            if reached:
                pa, pb = _branch(a, ia), _branch(b, ib)
                path = pa[::-1] + pb[1:]
                return path if it % 2 == 0 else path[::-1]
    return None


def _branch(tree: tuple[list[np.ndarray], list[int]], i: int) -> list[np.ndarray]:
    nodes, parents = tree
    out = []
    while i >= 0:
        out.append(nodes[i])
        i = parents[i]
    return out
