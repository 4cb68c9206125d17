"""A teaching scene (``--scenario teach --seed N``): containers, the colour -> container assignment, the objects.

Containers are flat mats (as thick as a pad, :data:`CONTAINER_RGBA`, a violet no object has). Flat, because
then the release and collision model of a pad holds for them unchanged (the arm releases just above the
top, nothing to clear), an object dropped on one comes to rest on it with no wall to bounce off or tip on,
and the scene camera sees the whole of it from any side (no wall hides its inside or the object in it).

Each of the scenario's colours gets one container, of random size (each side in ``container_size``) and
place on the table: inside the table, clear of the recognition area and the robot's footprint, apart from
the other containers, and within reach (every release slot of it has an IK solution for the cell's
robot). The assignment colour -> container is a random permutation. The demonstrator takes one object of
each colour, in random order, from random places in the recognition area and releases it over a random point
of its container. The sorting scene after teaching: one cube of every taught colour and of every ``unknown``
colour, at random in the recognition area.

Ground truth: for the world to build and scoring to check; the decision path never reads it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wsort.config import Box2D, Cell, CubePlacement, Scenario
from wsort.errors import InputError

if TYPE_CHECKING:
    from wsort.motion.planner import MotionPlanner

CONTAINER_RGBA = (0.45, 0.15, 0.60, 1.0)  # violet (hue 280 deg): no object, hand or marker colour
CONTAINER_GAP = 0.03  # [m] between two containers, and from the recognition area and the robot's footprint
TABLE_INSET = 0.01  # [m] containers stay this far inside the table's edge
DROP_INSET = 0.025  # [m] the demonstrator releases at least this far inside its container's edge
MAX_DRAWS = 4000


@dataclass(frozen=True)
class TeachLayout:
    """One teaching scene.

    Attributes:
        containers: The mats [m], cell frame.
        assignment: Colour -> index into ``containers``.
        demo: The demonstrated objects, one per taught colour, in the order shown.
        drops: Where the demonstrator releases each of ``demo`` (x, y) [m].
        sort: The cubes of the sorting scene after teaching (taught and unknown colours).
    """

    containers: tuple[Box2D, ...]
    assignment: dict[str, int]
    demo: tuple[CubePlacement, ...]
    drops: tuple[tuple[float, float], ...]
    sort: tuple[CubePlacement, ...]

    def container_of(self, color: str) -> Box2D | None:
        i = self.assignment.get(color)
        return None if i is None else self.containers[i]


def scene_cell(cell: Cell, scenario: Scenario | None) -> Cell:
    """The cell as a scene of ``scenario`` has it: a teaching scene's containers replace the pads."""
    import dataclasses

    return dataclasses.replace(cell, pads={}) if scenario is not None and scenario.mode == "teach" else cell


def _clear(a: Box2D, b: Box2D, gap: float) -> bool:
    """``a`` and ``b`` are at least ``gap`` [m] apart along x or along y."""
    return a.x[1] + gap <= b.x[0] or b.x[1] + gap <= a.x[0] or a.y[1] + gap <= b.y[0] or b.y[1] + gap <= a.y[0]


def _reachable(planner: MotionPlanner, box: Box2D, edge: float) -> bool:
    """Every corner slot (``DROP_INSET`` inside) and the centre has a release IK solution."""
    from wsort.errors import UnreachableError

    inset = max(DROP_INSET, edge)
    pts = [box.center] + [(x, y) for x in (box.x[0] + inset, box.x[1] - inset) for y in (box.y[0] + inset, box.y[1] - inset)]
    q0 = planner.capture_configuration()
    try:
        for x, y in pts:
            planner.release_goals(q0, float(x), float(y))
    except UnreachableError:
        return False
    return True


def _random_cubes(cell: Cell, colors: list[str], rng: np.random.Generator, scenario: Scenario) -> list[CubePlacement]:
    area = cell.recognition_area
    radius = cell.cube.edge * math.sqrt(2) / 2
    margin = scenario.border + radius
    out: list[CubePlacement] = []
    for _ in range(MAX_DRAWS):
        if len(out) == len(colors):
            return out
        x = float(rng.uniform(area.x[0] + margin, area.x[1] - margin))
        y = float(rng.uniform(area.y[0] + margin, area.y[1] - margin))
        yaw = float(rng.uniform(0.0, math.pi / 2))
        if all(math.hypot(x - c.x, y - c.y) >= 2 * radius + scenario.min_gap for c in out):
            out.append(CubePlacement(colors[len(out)], x, y, yaw))
    raise InputError(f"scenario {scenario.name}: {len(colors)} cubes do not fit in the recognition area")


def teach_layout(cell: Cell, scenario: Scenario, seed: int = 0) -> TeachLayout:
    """The teaching scene of ``scenario`` (mode ``teach``) for ``cell``'s robot, deterministic in ``seed``.

    Raises:
        InputError: The containers do not fit on the table within reach.
    """
    from wsort.motion.planner import MotionPlanner

    rng = np.random.default_rng([seed, 15])
    colors = list(scenario.colors)
    planner = MotionPlanner(cell)
    lo, hi = scenario.container_size
    t, area, fp = cell.table, cell.recognition_area, cell.footprint
    containers: list[Box2D] = []
    for _ in range(MAX_DRAWS):
        if len(containers) == len(colors):
            break
        sx, sy = (float(v) for v in rng.uniform(lo, hi, 2))
        cx = float(rng.uniform(t.x[0] + TABLE_INSET + sx / 2, t.x[1] - TABLE_INSET - sx / 2))
        cy = float(rng.uniform(t.y[0] + TABLE_INSET + sy / 2, t.y[1] - TABLE_INSET - sy / 2))
        box = Box2D((cx - sx / 2, cx + sx / 2), (cy - sy / 2, cy + sy / 2))
        if not _clear(box, area, CONTAINER_GAP) or (fp is not None and not _clear(box, fp, CONTAINER_GAP)):
            continue
        if not all(_clear(box, c, CONTAINER_GAP) for c in containers) or not _reachable(planner, box, cell.cube.edge):
            continue
        containers.append(box)
    if len(containers) < len(colors):
        raise InputError(f"scenario {scenario.name}: {len(colors)} containers of {lo}-{hi} m do not fit on the table "
                         f"within reach of the {cell.robot.name}")
    perm = [int(i) for i in rng.permutation(len(colors))]
    assignment = {c: perm[i] for i, c in enumerate(colors)}
    order = [colors[int(i)] for i in rng.permutation(len(colors))]
    demo = _random_cubes(cell, order, rng, scenario)
    drops = []
    for cube in demo:
        box = containers[assignment[cube.color]]
        drops.append((float(rng.uniform(box.x[0] + DROP_INSET, box.x[1] - DROP_INSET)),
                      float(rng.uniform(box.y[0] + DROP_INSET, box.y[1] - DROP_INSET))))
    sort_colors = [colors[int(i)] for i in rng.permutation(len(colors))] + list(scenario.unknown)
    sort = _random_cubes(cell, sort_colors, rng, scenario)
    return TeachLayout(tuple(containers), assignment, tuple(demo), tuple(drops), tuple(sort))


__all__ = ["CONTAINER_RGBA", "TeachLayout", "scene_cell", "teach_layout"]
