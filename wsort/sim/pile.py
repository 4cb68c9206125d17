"""A pile: objects dropped in physics so they touch and some rest on others (``mode: pile`` scenarios).

Set-up only (the simulator's side): the drop is seeded, and drawn again (up to :data:`MAX_DROPS` times, each a
new deterministic draw) until at least :data:`MIN_STACKED` objects rest on others, every one lies inside the
pile's area and the pile stays at rest (:data:`STAY_S`), so every seed gives a pile. The loop never learns which ones are stacked: it sees the camera image.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wsort.config import Scenario
from wsort.sim.scenarios import placements

if TYPE_CHECKING:
    from wsort.sim.world import SimCube, SimWorld

MAX_DROPS = 12  # draws of a pile before the last one is kept as it fell
MIN_STACKED = 2  # objects resting on others that make a pile (the "at least 2")
STACKED_MARGIN = 0.005  # [m] a centre this much above resting on the table rests on something else
SETTLE_MAX_S = 1.5  # [s] simulated time each drop may take to come to rest
SETTLE_CHECK_STEPS = 24  # physics steps between checks of rest
INSIDE_SLACK = 0.002  # [m] an object this close to a wall by its footprint touches it, not its top
REST_SPEED = 0.003  # [m/s] every object slower than this: the pile is at rest
STAY_S = 3.0  # [s] a pile at rest must stay so this long (simulated) ...
STAY_TOLERANCE = 0.003  # [m] ... every object moving less than this


def stacked(world: SimWorld) -> list[SimCube]:
    """Ground truth: the objects resting on others (centre above resting on the table; set-up and scoring)."""
    out = []
    for c in world.cubes:
        z = float(world.body_pose(c.body)[2, 3])
        if z > world.object_kind(c).height / 2 + STACKED_MARGIN:
            out.append(c)
    return out


def _inside(world: SimWorld, scenario: Scenario) -> bool:
    """Every object inside the pile's area by its own footprint (none leaning on a wall's top)."""
    for c in world.cubes:
        x, y = (float(v) for v in world.body_pose(c.body)[:2, 3])
        margin = world.object_kind(c).footprint_radius - INSIDE_SLACK
        if scenario.container is not None:
            if not world.cell.containers[scenario.container].contains(x, y, margin):
                return False
        elif not world.cell.recognition_area.contains(x, y, margin):
            return False
    return True


def _stays(world: SimWorld) -> bool:
    """Whether the pile stays as it is for :data:`STAY_S` more (a tower leaning on a wall may creep and fall
    later: it is not a pile at rest)."""
    before = {c.body: world.body_pose(c.body)[:3, 3].copy() for c in world.cubes}
    world.step(int(STAY_S / world.dt))
    return all(float(np.linalg.norm(world.body_pose(c.body)[:3, 3] - before[c.body])) <= STAY_TOLERANCE
               for c in world.cubes)


def _settle(world: SimWorld) -> None:
    steps = int(SETTLE_MAX_S / world.dt)
    for _ in range(0, steps, SETTLE_CHECK_STEPS):
        world.step(SETTLE_CHECK_STEPS)
        if all(world.cube_speed(c) < REST_SPEED for c in world.cubes):
            return


def _drop_height(world: SimWorld, x: float, y: float, radius: float) -> float:
    """The highest top [m] of the objects whose footprint comes within ``radius`` of (x, y) (0: the floor)."""
    top = 0.0
    for c in world.cubes:
        k = world.object_kind(c)
        cx, cy, cz = (float(v) for v in world.body_pose(c.body)[:3, 3])
        if (cx - x) ** 2 + (cy - y) ** 2 < (radius + k.footprint_radius) ** 2:
            top = max(top, cz + k.height / 2)
    return top


def drop_pile(world: SimWorld, scenario: Scenario, seed: int, count: int | None = None) -> int:
    """Drop the scenario's objects into the world one by one, each ``drop_height`` above what lies under it, each
    left to come to rest, until they make a pile; returns the draw kept (0-based)."""
    import dataclasses

    attempt = 0
    for attempt in range(MAX_DROPS):
        for c in list(world.cubes):
            world.remove_cube(c)
        for pl in placements(world.cell, scenario, seed, count, attempt=attempt):
            kind = world.cell.kind(pl.kind)
            z = _drop_height(world, pl.x, pl.y, kind.footprint_radius) + scenario.drop_height + kind.height / 2
            world.spawn_cube(dataclasses.replace(pl, z=z))
            _settle(world)
        if (len(stacked(world)) >= min(MIN_STACKED, len(world.cubes) - 1) and _inside(world, scenario)
                and _stays(world)):
            break
    world.pile_draw = attempt
    return attempt
