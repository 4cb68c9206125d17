"""The compiled distance core is built, and it answers exactly as the Python one (the reference)."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from wsort.config import load_cell
from wsort.motion.arm_collision import arm_collision_model, carried_cube
from wsort.motion.collision import (
    CollisionScene,
    cell_obstacles,
    cube_obstacle,
)
from wsort.motion.distance_core import compiled_core_unavailable
from wsort.motion.kinematics import arm_kinematics, top_down_pose
from wsort.motion.path import BlendedPath


@pytest.fixture(scope="module")
def setup():
    cell = load_cell()
    return cell, arm_kinematics(cell.robot), arm_collision_model(cell.robot)


def test_the_compiled_core_is_built(setup) -> None:
    """The package's install builds it (hatch_build.py); without it planning is slower, not different. Set
    WSORT_DISTANCE_CORE=python to run the suite knowingly without it."""
    if os.environ.get("WSORT_DISTANCE_CORE") == "python":
        pytest.skip("WSORT_DISTANCE_CORE=python: the Python core was chosen")
    assert compiled_core_unavailable() is None
    cell, _kin, arm = setup
    assert CollisionScene(arm, cell_obstacles(cell)).core == "compiled"
    assert CollisionScene(arm, cell_obstacles(cell), core="python").core == "python"


def test_an_unknown_core_is_refused(setup) -> None:
    cell, _kin, arm = setup
    with pytest.raises(ValueError, match="distance core 'fast'"):
        CollisionScene(arm, cell_obstacles(cell), core="fast")


@pytest.mark.parametrize("carrying", [False, True])
def test_both_cores_check_paths_alike(setup, carrying: bool) -> None:
    """Seeded paths among cubes, free and colliding, with and without a carried cube or a target: the same
    verdicts, contacts, positions, query counts and clearances from both cores (same coal distances, same
    pair order, same memory)."""
    if compiled_core_unavailable() is not None:
        pytest.skip(f"compiled distance core: {compiled_core_unavailable()}")
    cell, kin, arm = setup
    rng = np.random.default_rng(7)
    cubes = [cube_obstacle(f"cube {i}", *rng.uniform([0.14, -0.14], [0.32, 0.14]), float(rng.uniform(0, math.pi)),
                           cell.cube.edge) for i in range(5)]
    obstacles = cell_obstacles(cell) + cubes
    target = None if carrying else cube_obstacle("target", 0.22, 0.0, 0.3, cell.cube.edge, -0.001)
    carried = carried_cube(cell.cube.edge, 0.0115) if carrying else None
    scenes = [CollisionScene(arm, obstacles, carried, target, core=c) for c in ("compiled", "python")]
    seed = np.array([0.0, 0.0, 0.0, 0.0, 1.5708, 0.0])
    n_free = 0
    for _ in range(25):
        a, b = (kin.ik(top_down_pose(*rng.uniform([0.14, -0.16, 0.01], [0.32, 0.16, 0.12]), 0.0), seed)
                for _ in range(2))
        path = BlendedPath(np.stack([a, b]), [])
        fast, ref = (s.check_path(path, path.length) for s in scenes)
        assert fast == ref
        n_free += fast.free
        for q in path(np.linspace(0.0, path.length, 7)):
            assert scenes[0].clearance(q) == scenes[1].clearance(q)
            assert scenes[0].in_collision(q) == scenes[1].in_collision(q)
            assert scenes[0].contact(q) == scenes[1].contact(q)
    assert 0 < n_free < 25  # both kinds of path were compared


def test_a_robots_collision_meshes_are_convex_hulls_that_both_cores_answer_alike() -> None:
    """The Panda's collision meshes (pybullet_data) become their convex hulls, which hold every vertex of the
    mesh (a check against them is conservative), and the compiled core answers on them as the Python one:
    seeded configurations over the joint ranges, among the cell's boxes and a cube, many of them colliding."""
    import coal
    import pinocchio as pin

    if compiled_core_unavailable() is not None:
        pytest.skip(f"compiled distance core: {compiled_core_unavailable()}")
    cell = load_cell().with_robot("panda")
    arm = arm_collision_model(cell.robot)
    hulls = [o.geometry for o in arm.geom.geometryObjects]
    assert hulls and all(isinstance(g, coal.Convex) for g in hulls)
    raw = pin.buildGeomFromUrdf(pin.buildModelFromUrdf(str(cell.robot.urdf)), str(cell.robot.urdf),
                                pin.GeometryType.COLLISION, package_dirs=[str(d) for d in cell.robot.package_dirs])
    mesh = next(o.geometry for o in raw.geometryObjects if isinstance(o.geometry, coal.BVHModelBase))
    mesh.buildConvexHull(True, "Qt")
    hull = mesh.convex
    normals, offsets = np.array(hull.normals()), np.array(hull.offsets())
    vertices = np.array(mesh.vertices())
    assert np.all(vertices @ normals.T + offsets <= 1e-9)  # inside (or on) every face of the hull (n.x + d <= 0)
    obstacles = cell_obstacles(cell) + [cube_obstacle("cube", 0.45, 0.05, 0.3, cell.cube.edge)]
    scenes = [CollisionScene(arm, obstacles, core=c) for c in ("compiled", "python")]
    assert [s.core for s in scenes] == ["compiled", "python"]
    kin = arm_kinematics(cell.robot)
    rng = np.random.default_rng(5)
    hits = 0
    for _ in range(300):
        q = rng.uniform(kin.lower, kin.upper)
        fast, ref = scenes[0].clearance(q), scenes[1].clearance(q)
        assert fast == pytest.approx(ref, abs=1e-9)
        if abs(ref) > 1e-6:
            assert scenes[0].in_collision(q) == scenes[1].in_collision(q) == (ref <= 0)
        hits += ref <= 0
    assert 0 < hits < 300
