"""Bodies of the object kinds (cube, ball, upright cylinder) and of containers (four walls) in PyBullet."""

from __future__ import annotations

import math
from collections.abc import Sequence

from wsort.config.objects import Container, ObjectKind
from wsort.sim._pybullet import p

CONTAINER_RGBA = (0.55, 0.55, 0.58, 1.0)  # grey walls: no object colour's hue
# PyBullet's own sphere visual is a coarse polygon whose outline is a few per cent inside the true sphere (an
# apparent radius 3 % short, ~7 mm of height on a pile): the balls are drawn as a finer UV sphere instead.
SPHERE_SEGMENTS = (48, 24)  # (around, pole to pole)


def _sphere_mesh(radius: float) -> tuple[list[list[float]], list[int], list[list[float]]]:
    """A UV sphere of ``radius`` [m]: vertices, triangle indices (outward), normals."""
    n_around, n_polar = SPHERE_SEGMENTS
    verts, normals = [], []
    for i in range(n_polar + 1):
        th = math.pi * i / n_polar
        for j in range(n_around + 1):
            ph = 2 * math.pi * j / n_around
            nrm = [math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)]
            normals.append(nrm)
            verts.append([radius * c for c in nrm])
    idx = []
    for i in range(n_polar):
        for j in range(n_around):
            a, b = i * (n_around + 1) + j, (i + 1) * (n_around + 1) + j
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return verts, idx, normals


def create_object(client: int, kind: ObjectKind, rgba: Sequence[float], position: Sequence[float],
                  orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> int:
    """A dynamic body of ``kind`` with its centre at ``position`` (x, y, z) [m], ``orientation`` a quaternion.

    The friction anchor keeps static contacts in place (a cube squeezed by fingers); a ball gets PyBullet's
    rolling and spinning friction so it comes to rest.
    """
    if kind.shape == "ball":
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=kind.radius, physicsClientId=client)
        verts, idx, normals = _sphere_mesh(kind.radius)
        vis = p.createVisualShape(p.GEOM_MESH, vertices=verts, indices=idx, normals=normals, rgbaColor=list(rgba),
                                  physicsClientId=client)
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
