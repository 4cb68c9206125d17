"""Bodies of the object kinds (cube, ball, upright cylinder) and of containers (four walls) in PyBullet."""

from __future__ import annotations

from collections.abc import Sequence

from wsort.config.objects import Container, ObjectKind
from wsort.sim._pybullet import p

CONTAINER_RGBA = (0.55, 0.55, 0.58, 1.0)  # grey walls: no object colour's hue


def create_object(client: int, kind: ObjectKind, rgba: Sequence[float], position: Sequence[float],
                  orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> int:
    """A dynamic body of ``kind`` with its centre at ``position`` (x, y, z) [m], ``orientation`` a quaternion.

    The friction anchor keeps static contacts in place (a cube squeezed by fingers); a ball gets PyBullet's
    rolling and spinning friction so it comes to rest.
    """
    if kind.shape == "ball":
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=kind.radius, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_SPHERE, radius=kind.radius, rgbaColor=list(rgba), physicsClientId=client)
    elif kind.shape == "cylinder":
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=kind.radius, height=kind.height, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=kind.radius, length=kind.height, rgbaColor=list(rgba),
                                  physicsClientId=client)
    else:
        half = [kind.size / 2] * 3
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=client)
    body = p.createMultiBody(kind.mass, col, vis, list(position), list(orientation), physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=kind.lateral_friction, rollingFriction=kind.rolling_friction,
                     spinningFriction=kind.spinning_friction, frictionAnchor=1, physicsClientId=client)
    return body


def create_container(client: int, container: Container, rgba: Sequence[float] = CONTAINER_RGBA) -> list[int]:
    """The four static walls of ``container`` on the table top (its floor is the table); their bodies."""
    bodies = []
    for center, size in container.walls():
        half = [s / 2 for s in size]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=client)
        bodies.append(p.createMultiBody(0, col, vis, list(center), physicsClientId=client))
    return bodies


__all__ = ["CONTAINER_RGBA", "create_container", "create_object"]
