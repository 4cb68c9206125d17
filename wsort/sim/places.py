"""Scoring where objects end: in the place their (colour, shape) rule names, and the pile's audit.

Ground truth, for scoring only. An object is sorted when its centre lies inside its rule's place (a bin's
inner extent) and it rests there, low (below :data:`IN_PLACE_HEIGHTS` of its own height: on the floor or on
another object inside the walls, not held over it). :class:`PileAudit` watches every physics step for an object that leaves the
pile's container without being held by the tool: knocked out by the arm (or by a ball the arm moved).
"""

from __future__ import annotations

import math

from wsort.config.objects import Container
from wsort.sim.scoring import REST_SPEED, CubeScore  # (REST_SPEED: settle)
from wsort.sim.world import SimCube, SimWorld
from wsort.sort.placing import Placing

IN_PLACE_HEIGHTS = 3.0  # a sorted object's centre is below this many of its heights: in the place (maybe on
# another object, inside a bin's walls), not held over it
SETTLE_MAX_S = 3.0  # [s] simulated time objects may take to come to rest before they are scored
SETTLE_CHECK_STEPS = 24  # physics steps between checks of rest
HELD_GRACE_S = 0.5  # [s] an object dropped by the tool this recently is falling into place, not knocked


def place_of(world: SimWorld, cube: SimCube, placing: Placing) -> str | None:
    """Ground truth: the name of the place (:meth:`Placing.places`) the object rests in, else ``None``."""
    T = world.body_pose(cube.body)
    x, y, z = (float(v) for v in T[:3, 3])
    kind = world.object_kind(cube)
    if z > IN_PLACE_HEIGHTS * kind.height:
        return None  # held over it
    for name, area in placing.places.items():
        if area.contains(x, y):
            return name
    return None


def settle(world: SimWorld, max_s: float = SETTLE_MAX_S) -> None:
    """Step the world until every object is at rest (or ``max_s`` [s] of simulated time): before scoring."""
    for _ in range(int(max_s / world.dt / SETTLE_CHECK_STEPS) + 1):
        if all(world.cube_speed(c) < REST_SPEED for c in world.cubes):
            return
        world.step(SETTLE_CHECK_STEPS)


def score_by_rules(world: SimWorld, placing: Placing) -> list[CubeScore]:
    """Every object's fate against the rule: sorted when it rests in the place of its colour and shape."""
    out = []
    for cube in world.cubes:
        T = world.body_pose(cube.body)
        x, y, z = (float(v) for v in T[:3, 3])
        where = place_of(world, cube, placing)
        want = placing.target(cube.color, cube.shape)
        inset = None
        if where is not None:
            a = placing.places[where]
            inset = min(x - a.x[0], a.x[1] - x, y - a.y[0], a.y[1] - y)
        pl = cube.placement
        start = (pl.x, pl.y, world.object_kind(cube).height / 2 if pl.z is None else pl.z)
        out.append(CubeScore(cube.color, start, (x, y, z), where, where is not None and where == want, inset))
    return out


class PileAudit:
    """Objects that leave the pile's container without the tool holding them (scoring only).

    Called after every physics step. An object inside the container (its centre inside the walls) that is
    next seen outside them, and that the tool did not hold within :data:`HELD_GRACE_S`, was knocked out.
    """

    def __init__(self, world: SimWorld, container: Container) -> None:
        self.world, self.container = world, container
        self.knocked: list[str] = []
        self._inside = {c.body: self._in(c) for c in world.cubes}
        self._held_t: dict[int, float] = {}

    def _in(self, cube: SimCube) -> bool:
        x, y = (float(v) for v in self.world.body_pose(cube.body)[:2, 3])
        return self.container.contains(x, y)

    def _held(self) -> set[int]:
        tool = self.world.tool
        sealed = getattr(tool, "sealed_body", None)
        if sealed is not None:
            return {sealed}
        fingers = set(tool.links)
        return {c.body for c in self.world.cubes
                if sum(1 for link, other, _f in self.world.robot_contacts()
                       if link in fingers and other == self.world.body_name(c.body)) >= 2}

    def __call__(self, *_: object) -> None:
        w = self.world
        for b in self._held():
            self._held_t[b] = w.time
        for c in w.cubes:
            now = self._in(c)
            unheld = w.time - self._held_t.get(c.body, -math.inf) > HELD_GRACE_S
            if self._inside.get(c.body) and not now and unheld:
                x, y, z = (float(v) for v in w.body_pose(c.body)[:3, 3])
                self.knocked.append(f"{w.body_name(c.body)} ({c.color} {c.shape}) left the {self.container.name} "
                                    f"at t={w.time:.2f} s, at ({x:.3f}, {y:.3f}, {z:.3f}) m, not held")
            self._inside[c.body] = now


__all__ = ["PileAudit", "place_of", "score_by_rules", "settle"]
