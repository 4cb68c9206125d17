"""A simulated demonstrator: a hand-like body that shows the sorting rule, one object per colour.

The hand (palm, thumb, finger and forearm, in a skin tone that no object, container or marker has, and too
pale for any colour range: saturation ~90 of 255) is visual only and moved kinematically, along minimum-jerk
segments. For each object of the teaching scene it comes from its rest pose, descends over the object,
closes on it (from then the object follows the hand kinematically), lifts it, carries it over the object's
container, lowers it to :data:`RELEASE_DROP` above the container's top, opens (the object is a free physics
body again, at rest: it really falls and comes to rest in physics), waits, and withdraws to its rest pose.

What it did (the true release positions) is ground truth: scoring reads it, the learner never does.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from wsort.sim._pybullet import p
from wsort.sim.teach_scene import TeachLayout
from wsort.sim.world import SimCube, SimWorld

HAND_RGBA = (0.93, 0.74, 0.60, 1.0)  # skin: hue 25 deg, saturation 0.35 (no colour range takes it)
HAND_REST = (0.58, -0.42, 0.32)  # [m] the operator's side, off the table
CARRY_HEIGHT = 0.13  # [m] the held object's centre above the table while carried
RELEASE_DROP = 0.03  # [m] the object's bottom above the container's top when the hand opens
SPEED = 0.45  # [m/s] mean speed of a hand segment
MIN_SEGMENT_S = 0.4  # [s]
GRAB_S = 0.3  # [s] the hand closes
RELEASE_WAIT_S = 0.5  # [s] the hand holds still after opening (the object falls and settles)
PAUSE_S = 0.4  # [s] at the rest pose between two objects


@dataclass(frozen=True)
class Release:
    """Ground truth of one demonstrated release: the object, where the hand opened [m] and when [s]."""

    color: str
    xy: tuple[float, float]
    z: float
    t: float


def _hand_shapes(edge: float) -> tuple[list[list[float]], list[list[float]]]:
    """Half extents and positions [m] of the hand's boxes in its frame (origin: the held object's centre)."""
    half = edge / 2
    halves = [[0.035, 0.045, 0.008], [0.008, 0.008, 0.02], [0.008, 0.008, 0.02], [0.02, 0.025, 0.06]]
    positions = [[0.0, 0.0, half + 0.016], [0.0, -(half + 0.009), 0.004], [0.0, half + 0.009, 0.004],
                 [0.0, 0.0, half + 0.085]]
    return halves, positions


class Demonstrator:
    """The hand in a world; :meth:`demonstrate` steps the world through one teaching demonstration."""

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        c = world.client
        halves, positions = _hand_shapes(world.cell.cube.edge)
        vis = p.createVisualShapeArray(shapeTypes=[p.GEOM_BOX] * len(halves), halfExtents=halves,
                                       visualFramePositions=positions, rgbaColors=[list(HAND_RGBA)] * len(halves),
                                       physicsClientId=c)
        self.body = p.createMultiBody(0, -1, vis, list(HAND_REST), physicsClientId=c)
        self.position = np.array(HAND_REST, dtype=float)
        self.held: SimCube | None = None
        self._held_orn: list[float] = [0.0, 0.0, 0.0, 1.0]
        self.releases: list[Release] = []

    def _place(self, pos: np.ndarray, vel: np.ndarray) -> None:
        c = self.world.client
        p.resetBasePositionAndOrientation(self.body, pos.tolist(), [0, 0, 0, 1], physicsClientId=c)
        if self.held is not None:
            p.resetBasePositionAndOrientation(self.held.body, pos.tolist(), self._held_orn, physicsClientId=c)
            p.resetBaseVelocity(self.held.body, vel.tolist(), [0, 0, 0], physicsClientId=c)
        self.position = pos

    def _move(self, goal: tuple[float, float, float], duration: float | None = None) -> Iterator[None]:
        """Minimum-jerk segment to ``goal`` [m]; yields after every physics step."""
        start, end = self.position.copy(), np.asarray(goal, dtype=float)
        dist = float(np.linalg.norm(end - start))
        T = duration if duration is not None else max(MIN_SEGMENT_S, dist / SPEED)
        n = max(1, round(T / self.world.dt))
        for k in range(1, n + 1):
            s = k / n
            blend = 10 * s**3 - 15 * s**4 + 6 * s**5
            dblend = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
            self._place(start + (end - start) * blend, (end - start) * dblend)
            self.world.step()
            yield

    def _hold(self, seconds: float) -> Iterator[None]:
        for _ in range(max(1, round(seconds / self.world.dt))):
            self._place(self.position, np.zeros(3))
            self.world.step()
            yield

    def show(self, cube: SimCube, drop_xy: tuple[float, float]) -> Iterator[None]:
        """Take ``cube``, carry it over ``drop_xy`` [m], release it there, withdraw."""
        w, edge = self.world, self.world.cell.cube.edge
        pos, orn = p.getBasePositionAndOrientation(cube.body, physicsClientId=w.client)
        x, y = float(pos[0]), float(pos[1])
        yield from self._move((x, y, CARRY_HEIGHT))
        yield from self._move((x, y, float(pos[2])), 0.6)
        yield from self._hold(GRAB_S)
        self.held, self._held_orn = cube, list(orn)
        # carried through the air by a hand that goes around everything: it touches nothing on the way
        p.setCollisionFilterGroupMask(cube.body, -1, 0, 0, physicsClientId=w.client)
        yield from self._move((x, y, CARRY_HEIGHT), 0.6)
        yield from self._move((drop_xy[0], drop_xy[1], CARRY_HEIGHT))
        z_release = w.cell.pad_thickness + RELEASE_DROP + edge / 2
        yield from self._move((drop_xy[0], drop_xy[1], z_release), 0.6)
        yield from self._hold(0.2)
        self.held = None  # the hand opens: the object is a free body, at rest, in physics from here
        p.resetBaseVelocity(cube.body, [0, 0, 0], [0, 0, 0], physicsClientId=w.client)
        p.setCollisionFilterGroupMask(cube.body, -1, 1, -1, physicsClientId=w.client)
        self.releases.append(Release(cube.color, (float(self.position[0]), float(self.position[1])), z_release, w.time))
        yield from self._hold(RELEASE_WAIT_S)
        yield from self._move((drop_xy[0], drop_xy[1], CARRY_HEIGHT + 0.05), 0.6)
        yield from self._move(HAND_REST)
        yield from self._hold(PAUSE_S)

    def demonstrate(self, layout: TeachLayout, on_step: Callable[[], None] | None = None) -> list[Release]:
        """Show every object of ``layout`` (the world holds its ``demo`` cubes, spawned in that order)."""
        cubes = {c.color: c for c in self.world.cubes}
        steps = [self._hold(PAUSE_S)]
        steps += [self.show(cubes[pl.color], drop) for pl, drop in zip(layout.demo, layout.drops, strict=True)]
        for seq in steps:
            for _ in seq:
                if on_step is not None:
                    on_step()
        return self.releases


__all__ = ["HAND_RGBA", "Demonstrator", "Release"]
