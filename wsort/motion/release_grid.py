"""A pad's release configurations over a grid of places on it, for the best bound (:mod:`wsort.motion.best_bound`).

Every place at most ``RELEASE_PITCH`` from its neighbours where a cube lies wholly on the pad, with every IK
branch there (distinct in the joints other than the yaw joint, which a release leaves free). Solved once per
process for a robot, pad and IK start, and shared read-only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wsort.errors import UnreachableError
from wsort.motion.planner import MotionPlanner

RELEASE_PITCH = 0.005  # [m] greatest distance between neighbouring places of a pad's grid of releases
RELEASE_MEMO = 64  # pads' release grids remembered per process (release_places)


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


_release_memo: dict[tuple[object, ...], Releases] = {}

__all__ = ["RELEASE_MEMO", "RELEASE_PITCH", "Releases", "release_places"]
