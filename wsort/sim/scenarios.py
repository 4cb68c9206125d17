"""Where a scenario puts its objects: fixed placements from data, a seeded random draw, or a seeded pile drop."""

from __future__ import annotations

import math

import numpy as np

from wsort.config import Cell, CubePlacement, Scenario
from wsort.errors import InputError

MAX_DRAWS = 20000  # rejection-sampling attempts before giving up
PILE_CLUSTER_SHARE = 1.25  # a pile's objects drop over a disc of this x (count x footprint)^0.5 radius: they pile up


def _kind_of(cell: Cell, kinds: tuple[str, ...], rng: np.random.Generator) -> str:
    return kinds[int(rng.integers(len(kinds)))] if len(kinds) > 1 else kinds[0]


def placements(cell: Cell, scenario: Scenario, seed: int = 0, count: int | None = None,
               attempt: int = 0) -> list[CubePlacement]:
    """The objects of ``scenario``, in the order they appear.

    For ``random`` scenarios, ``count`` objects (default: the scenario's) are drawn with random colours, kinds
    and yaw inside the recognition area, at least ``scenario.border`` from its edge and ``scenario.min_gap``
    apart (between bounding circles), deterministically from ``seed``. A ``pile`` drops them (:func:`pile_drop`).
    ``attempt`` draws a pile again (another draw of the same seed).
    """
    if scenario.mode == "teach":  # the sorting scene after teaching
        from wsort.sim.teach_scene import scene_cell, teach_layout

        return list(teach_layout(scene_cell(cell, scenario), scenario, seed).sort)
    if scenario.mode in ("all", "sequential"):
        return list(scenario.cubes)
    n = scenario.count if count is None else count
    if n < 1:
        raise InputError(f"--cubes: expected at least 1, got {n}")
    if scenario.mode == "pile":
        return pile_drop(cell, scenario, seed, n, attempt)
    rng = np.random.default_rng(seed)
    area = cell.recognition_area
    out: list[CubePlacement] = []
    radii: list[float] = []
    for _ in range(MAX_DRAWS):
        if len(out) == n:
            break
        kind = _kind_of(cell, scenario.kinds, rng)  # (draws only when there is a choice: old seeds hold)
        radius = cell.kind(kind).footprint_radius
        margin = scenario.border + radius
        x = rng.uniform(area.x[0] + margin, area.x[1] - margin)
        y = rng.uniform(area.y[0] + margin, area.y[1] - margin)
        color = scenario.colors[int(rng.integers(len(scenario.colors)))]
        yaw = float(rng.uniform(0.0, math.pi / 2))
        if all(math.hypot(x - c.x, y - c.y) >= radius + r + scenario.min_gap for c, r in zip(out, radii, strict=True)):
            out.append(CubePlacement(cell.kind(kind).color or color, float(x), float(y), yaw, kind))
            radii.append(radius)
    if len(out) < n:
        raise InputError(f"--cubes: {n} objects do not fit in the recognition area with the scenario's gaps")
    return out


def pile_drop(cell: Cell, scenario: Scenario, seed: int, n: int, attempt: int = 0) -> list[CubePlacement]:
    """``n`` objects to drop in physics, one after another, over random points of a disc about one spot of the
    pile's area (:func:`wsort.sim.pile.drop_pile` drops each just above what lies under it).

    The spot is drawn near the middle of the container (or of the recognition area); the objects that land on
    others stay there when the ones under them hold (rolling friction, the walls); seeded by (``seed``, ``attempt``).
    """
    rng = np.random.default_rng([seed, attempt, 15])
    if scenario.container is not None:
        c = cell.containers[scenario.container]
        (cx, cy), (sx, sy) = c.center, c.size
    else:
        a = cell.recognition_area
        (cx, cy), (sx, sy) = a.center, a.size
    kinds = [cell.kind(_kind_of(cell, scenario.kinds, rng)) for _ in range(n)]
    r_max = max(k.footprint_radius for k in kinds)
    spread = PILE_CLUSTER_SHARE * r_max * math.sqrt(n) / 2
    hx, hy = sx / 2 - r_max, sy / 2 - r_max  # centres stay this far inside
    # the spot: near the middle (within a quarter along x, a sixth across), where the wrist camera sees a pile to
    # its top (it sees the iiwa's container just to its walls at the floor, less of it higher up)
    spot = (cx + hx * rng.uniform(-1.0, 1.0) / 4, cy + hy * rng.uniform(-1.0, 1.0) / 6)
    # colours as even as they go (3, 3, 2 of three), in a random order: a bin per colour holds its share
    colors = [scenario.colors[i % len(scenario.colors)] for i in range(n)]
    rng.shuffle(colors)
    out: list[CubePlacement] = []
    for kind, color_drawn in zip(kinds, colors, strict=True):
        ang, rad = rng.uniform(0.0, 2 * math.pi), spread * math.sqrt(rng.uniform(0.0, 1.0))
        x = float(np.clip(spot[0] + rad * math.cos(ang), cx - hx, cx + hx))
        y = float(np.clip(spot[1] + rad * math.sin(ang), cy - hy, cy + hy))
        color = kind.color or color_drawn
        out.append(CubePlacement(color, x, y, float(rng.uniform(0.0, math.pi / 2)), kind.name))
    return out
