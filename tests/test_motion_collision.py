"""Collision checking: table, cubes, target straddling, carried cube, self-collision, path checks; every test
runs on both distance cores (compiled and Python)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wsort.config import load_cell
from wsort.motion import collision, distance_core
from wsort.motion.arm_collision import arm_collision_model, carried_cube
from wsort.motion.collision import (
    CollisionScene,
    Obstacle,
    cell_obstacles,
    cube_obstacle,
)
from wsort.motion.kinematics import arm_kinematics, top_down_pose
from wsort.motion.path import BlendedPath


@pytest.fixture(params=["compiled", "python"], autouse=True)
def core(request, monkeypatch) -> str:
    """The distance core every scene of a test uses (test_motion_distance_cores.py fails when the compiled one
    is missing)."""
    if request.param == "compiled" and distance_core.compiled_core_unavailable() is not None:
        pytest.skip(f"compiled distance core: {distance_core.compiled_core_unavailable()}")
    monkeypatch.setattr(collision, "DEFAULT_CORE", request.param)
    return request.param


@pytest.fixture(scope="module")
def setup():
    cell = load_cell()
    return cell, arm_kinematics(cell.robot), arm_collision_model(cell.robot)


def _q(kin, x, y, z, yaw=0.0):
    return kin.ik(top_down_pose(x, y, z, yaw), np.array([math.atan2(y, x), 0, 0, 0, 1.5708, 0]))


def test_grasp_pose_free_but_too_low_hits_table(setup) -> None:
    cell, kin, arm = setup
    target = cube_obstacle("target", 0.22, 0.0, 0.3, cell.cube.edge, -0.001)
    scene = CollisionScene(arm, cell_obstacles(cell), None, target)
    assert scene.contact(_q(kin, 0.22, 0.0, 0.0115, 0.3)) is None
    c = scene.contact(_q(kin, 0.22, 0.0, 0.002, 0.3))
    assert c is not None and "table" in str(c)


def test_fingers_off_centre_hit_target(setup) -> None:
    """The open fingers straddle the target only when centred over it (12 mm off along the closing axis: hit)."""
    cell, kin, arm = setup
    target = cube_obstacle("target", 0.22, 0.0, 0.0, cell.cube.edge, -0.001)
    scene = CollisionScene(arm, cell_obstacles(cell), None, target)
    c = scene.contact(_q(kin, 0.22, 0.012, 0.0115, 0.0))  # closing axis at yaw 0 is +y
    assert c is not None and "target" in str(c)


def test_neighbour_cube_and_carried_cube(setup) -> None:
    cell, kin, arm = setup
    obs = cell_obstacles(cell) + [cube_obstacle("cube B", 0.27, 0.10, 0.0, cell.cube.edge)]
    q_over_b = _q(kin, 0.27, 0.10, 0.039)
    assert CollisionScene(arm, obs).contact(q_over_b) is None  # pad tips 31 mm up, cube + margin 30 mm
    # the carried cube hangs 2.5 mm below the pad tips
    c = CollisionScene(arm, obs, carried_cube(cell.cube.edge, 0.0115)).contact(q_over_b)
    assert c is not None and c.a == "carried cube" and c.b == "cube B"
    # at the grasp the carried cube rests (shrunk) just above the table: free
    assert CollisionScene(arm, cell_obstacles(cell), carried_cube(cell.cube.edge, 0.0115)).contact(
        _q(kin, 0.2, 0.0, 0.0115)) is None


def test_self_collision_and_free_poses(setup) -> None:
    cell, kin, arm = setup
    scene = CollisionScene(arm, [])
    assert scene.contact(np.array(cell.robot.home)) is None
    folded = np.array([0.0, -1.8, 1.6, 0.0, 2.1, 0.0])  # shoulder back, elbow and wrist folded onto the base
    assert scene.contact(folded) is not None


def test_path_check_finds_a_box_on_the_way(setup) -> None:
    cell, kin, arm = setup
    q0, q1 = _q(kin, 0.17, 0.10, 0.05), _q(kin, 0.17, -0.10, 0.05)
    path = BlendedPath(np.stack([q0, q1]), [])
    assert CollisionScene(arm, cell_obstacles(cell)).check_path(path, path.length).free
    wall = Obstacle("wall", (0.17, 0.0, 0.05), (0.10, 0.01, 0.10))
    res = CollisionScene(arm, cell_obstacles(cell) + [wall]).check_path(path, path.length)
    assert not res.free and res.contact is not None and res.contact.b == "wall"
    assert 0.0 < res.s < path.length


def test_path_check_rejects_a_path_outside_the_joint_limits(setup) -> None:
    """A path that passes a joint's position limit is not free, whatever the obstacles (and names the joint)."""
    cell, kin, arm = setup
    q0 = _q(kin, 0.2, 0.0, 0.08)
    q1 = q0.copy()
    q1[4] = kin.upper[4] + 0.05  # the wrist angle past its upper limit
    path = BlendedPath(np.stack([q0, q1]), [])
    res = CollisionScene(arm, []).check_path(path, path.length)
    assert not res.free and res.contact is not None and res.contact.b == "its position limit"
    assert arm.model.names[5] in res.contact.a and 0.0 < res.s <= path.length
    inside = BlendedPath(np.stack([q0, np.minimum(q1, kin.upper)]), [])
    assert CollisionScene(arm, []).check_path(inside, inside.length).free


def test_path_check_agrees_with_dense_sampling(setup) -> None:
    """Conservative advancement never misses what checking at 500 configurations finds (seeded paths)."""
    cell, kin, arm = setup
    rng = np.random.default_rng(0)
    obs = cell_obstacles(cell) + [cube_obstacle(f"c{i}", *rng.uniform([0.15, -0.12], [0.3, 0.12]), 0.0,
                                                cell.cube.edge) for i in range(4)]
    scene = CollisionScene(arm, obs)
    for _ in range(6):
        a = _q(kin, *rng.uniform([0.14, -0.14, 0.02], [0.3, 0.14, 0.12]))
        b = _q(kin, *rng.uniform([0.14, -0.14, 0.02], [0.3, 0.14, 0.12]))
        path = BlendedPath(np.stack([a, b]), [])
        dense = scene.first_collision(path(np.linspace(0, path.length, 500)))
        if dense is not None:
            assert not scene.check_path(path, path.length).free


def test_remembered_distances_give_the_exact_minimum(setup) -> None:
    """The scene computes only the pair groups whose remembered bound could still be the closest: along a
    random walk (carrying a cube among cubes) its clearance and collisions equal those of every pair."""
    import pinocchio as pin

    cell, kin, arm = setup
    obs = cell_obstacles(cell) + [cube_obstacle(f"cube {p}", *cell.points[p], 0.3, cell.cube.edge) for p in "BCD"]
    scene = CollisionScene(arm, obs, carried_cube(cell.cube.edge, 0.0115))
    # the same pairs, every one computed: the scene's model with all pairs active
    geom = scene._geom
    full, data = pin.GeometryData(geom), arm.model.createData()
    names = {ob.name for ob in obs}
    share = np.array([1.0 if geom.geometryObjects[cp.second].name in names else 0.5 for cp in geom.collisionPairs])
    assert 0 < np.sum(share == 0.5) < len(share)
    # every pair of the model belongs to exactly one group, the one the scene maps it to
    assert scene._masks.sum() == len(geom.collisionPairs)
    assert all(scene._masks[g, cp.first, cp.second] for cp, g in zip(geom.collisionPairs, scene._group_of, strict=True))
    rng = np.random.default_rng(3)
    q = _q(kin, 0.2, 0.0, 0.05)
    n_contacts = 0
    for step in range(1500):
        if step % 100 == 0:  # restart somewhere: a free pose above the table, or anywhere (often colliding)
            q = _q(kin, 0.2, 0.0, 0.05) if step % 200 == 0 else rng.uniform(kin.lower, kin.upper)
        q = np.clip(q + rng.normal(0.0, 0.01, q.shape), kin.lower, kin.upper)
        pin.computeDistances(arm.model, data, geom, full, q)
        d = np.array([r.min_distance for r in full.distanceResults])
        assert scene.clearance(q) == pytest.approx(float(np.min(share * d)), abs=1e-12)
        hit = scene.contact(q)
        assert (hit is not None) == bool(np.min(d) <= 0.0) == scene.in_collision(q)
        n_contacts += hit is not None
    assert 0 < n_contacts < 1500


def test_a_configuration_of_the_wrong_size_is_refused(setup) -> None:
    """Both cores raise ValueError (the compiled one must not read past the end of the array)."""
    cell, _kin, arm = setup
    scene = CollisionScene(arm, cell_obstacles(cell))
    for query in (scene.clearance, scene.in_collision, scene.contact):
        with pytest.raises(ValueError):
            query(np.zeros(arm.nq - 1))


def test_scenes_from_the_cached_layout_answer_as_scenes_built_from_scratch(setup) -> None:
    """A scene takes its pair groups from a layout its arm caches (per carried box, box count and target index)
    and its boxes' shapes from a cache of boxes: built after scenes of other boxes in every role, it answers
    exactly as the same scene built with both caches emptied (the same path checks, clearances, contacts)."""
    cell, kin, arm = setup
    rng = np.random.default_rng(11)
    carried = carried_cube(cell.cube.edge, 0.0115)
    target = cube_obstacle("target", 0.22, 0.0, 0.3, cell.cube.edge, -0.001)
    roles = [(None, None), (carried, None), (None, target), (carried, target)]

    def obstacles() -> list[Obstacle]:
        return cell_obstacles(cell) + [cube_obstacle(f"cube {i}", *rng.uniform([0.14, -0.14], [0.32, 0.14]),
                                                     float(rng.uniform(0, math.pi)), cell.cube.edge) for i in range(4)]

    seed = np.array([0.0, 0.0, 0.0, 0.0, 1.5708, 0.0])
    paths = [BlendedPath(np.stack([kin.ik(top_down_pose(*rng.uniform([0.14, -0.16, 0.01], [0.32, 0.16, 0.12]), 0.0),
                                          seed) for _ in range(2)]), []) for _ in range(8)]
    n_free = 0
    for carry, tgt in roles:
        boxes = obstacles()
        for other_carry, other_tgt in roles:  # the caches hold scenes of other boxes, of every role
            CollisionScene(arm, obstacles(), other_carry, other_tgt).check_path(paths[0], paths[0].length)
        cached = CollisionScene(arm, boxes, carry, tgt)
        arm._layouts.clear()
        collision._box_core.cache_clear()
        fresh = CollisionScene(arm, boxes, carry, tgt)
        assert fresh._layout is not cached._layout
        for path in paths:
            check = cached.check_path(path, path.length)
            assert check == fresh.check_path(path, path.length)
            n_free += check.free
            for q in path(np.linspace(0.0, path.length, 5)):
                assert cached.clearance(q) == fresh.clearance(q)
                assert cached.contact(q) == fresh.contact(q)
    assert 0 < n_free < 8 * len(roles)  # free and colliding paths were compared


def test_the_layout_cache_is_keyed_on_what_the_pairs_depend_on(setup) -> None:
    """The carried box, the number of boxes and which of them is the target each change a scene's pairs: each
    combination has its own layout, and asking again gives the same one."""
    cell, _kin, arm = setup
    carried = carried_cube(cell.cube.edge, 0.0115)
    n = 6
    alone = arm.scene_layout(None, n, ())
    assert arm.scene_layout(None, n, ()) is alone
    carrying = arm.scene_layout(carried, n, ())
    at_target = arm.scene_layout(carried, n, (n - 1,))
    more = arm.scene_layout(None, n + 1, ())
    other_cube = arm.scene_layout(carried_cube(cell.cube.edge, 0.02), n, ())
    assert len({id(layout) for layout in (alone, carrying, at_target, more, other_cube)}) == 5
    assert len(carrying.first) > len(alone.first)  # the carried cube against the boxes and the arm
    assert len(at_target.first) == len(carrying.first) - 1  # the target is not paired with the carried cube
    assert len(more.first) > len(alone.first)
    # a scene's pairs are its layout's, in its pinocchio model's order
    scene = CollisionScene(arm, cell_obstacles(cell) + [cube_obstacle("c", 0.2, 0.0, 0.0, cell.cube.edge)], carried)
    pairs = [(cp.first, cp.second) for cp in scene._geom.collisionPairs]
    assert pairs == list(zip(scene._layout.first.tolist(), scene._layout.second.tolist(), strict=True))
