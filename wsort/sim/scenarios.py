"""Where a scenario puts its cubes: fixed placements from data, or a seeded random draw."""

from __future__ import annotations

import math

import numpy as np

from wsort.config import Cell, CubePlacement, Scenario
from wsort.errors import InputError

MAX_DRAWS = 20000  # rejection-sampling attempts before giving up


def placements(cell: Cell, scenario: Scenario, seed: int = 0, count: int | None = None) -> list[CubePlacement]:
    """The cubes of ``scenario``, in the order they appear.

    For ``random`` scenarios, ``count`` cubes (default: the scenario's) are drawn with random colours and
    yaw inside the recognition area, at least ``scenario.border`` from its edge and ``scenario.min_gap``
    apart (between bounding circles), deterministically from ``seed``.
    """
    if scenario.mode == "teach":  # the sorting scene after teaching
        from wsort.sim.teach_scene import scene_cell, teach_layout

        return list(teach_layout(scene_cell(cell, scenario), scenario, seed).sort)
    if scenario.mode != "random":
        return list(scenario.cubes)
    n = scenario.count if count is None else count
    if n < 1:
        raise InputError(f"--cubes: expected at least 1, got {n}")
    rng = np.random.default_rng(seed)
    area = cell.recognition_area
    radius = cell.cube.edge * math.sqrt(2) / 2
    margin = scenario.border + radius
    out: list[CubePlacement] = []
    for _ in range(MAX_DRAWS):
        if len(out) == n:
            break
        x = rng.uniform(area.x[0] + margin, area.x[1] - margin)
        y = rng.uniform(area.y[0] + margin, area.y[1] - margin)
        color = scenario.colors[int(rng.integers(len(scenario.colors)))]
        yaw = float(rng.uniform(0.0, math.pi / 2))
        if all(math.hypot(x - c.x, y - c.y) >= 2 * radius + scenario.min_gap for c in out):
            out.append(CubePlacement(color, float(x), float(y), yaw))
    if len(out) < n:
        raise InputError(f"--cubes: {n} cubes do not fit in the recognition area with the scenario's gaps")
    return out
