"""Planning: grasp choice (37 deg cube), A-E x pads within limits, re-planning around a blocking box."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wsort.config import load_cell
from wsort.errors import UnreachableError
from wsort.motion.best_bound import _Stops
from wsort.motion.collision import CollisionScene, Obstacle, cube_obstacle
from wsort.motion.constants import PAD_SLOT_MARGIN, PLACE_WRIST_TURNS, PLACED_CUBE_MARGIN
from wsort.motion.limits import check_limits
from wsort.motion.moves import wrap_angle
from wsort.motion.planner import MotionPlanner, PlannerOptions
from wsort.motion.release_grid import release_places


@pytest.fixture(scope="module")
def planner() -> MotionPlanner:
    return MotionPlanner(load_cell())


@pytest.fixture(scope="module")
def q_capture(planner: MotionPlanner) -> np.ndarray:
    return planner.capture_configuration()


def _yaw_error_mod_90(a: float, b: float) -> float:
    d = (a - b) % (math.pi / 2)
    return min(d, math.pi / 2 - d)


def test_cube_at_37_degrees_is_gripped_squarely(planner: MotionPlanner, q_capture: np.ndarray) -> None:
    x, y = planner.cell.points["E"]
    yaw = math.radians(37)
    move = planner.plan_pick(q_capture, x, y, yaw)
    T = planner.kin.T_tool_to_base(move.trajectory.end)
    tool_yaw = math.atan2(-T[0, 1], T[1, 1])
    assert _yaw_error_mod_90(tool_yaw, yaw) < 1e-4  # square to the cube's faces
    assert T[2, 0] == pytest.approx(-1.0, abs=1e-6)  # pointing straight down
    np.testing.assert_allclose(T[:3, 3], [x, y, planner.z_grasp], atol=1e-5)
    # the chosen wrist turn is the best of 37 deg + k 90 deg: no other k is reached sooner
    from wsort.motion.limits import lower_bound
    q_end = move.trajectory.end
    for k in range(1, 4):
        q = q_end.copy()
        q[5] = (q[5] - k * math.pi / 2 + math.pi) % (2 * math.pi) - math.pi
        assert lower_bound(q_capture, q, planner.vmax, planner.amax) >= move.lower_bound_s - 1e-9
    assert move.tool_after == "grip"
    assert move.lower_bound_s == pytest.approx(lower_bound(q_capture, move.trajectory.end, planner.vmax,
                                                           planner.amax))


@pytest.mark.parametrize("point", ["A", "B", "C", "D", "E"])
def test_pick_and_place_to_every_pad_within_limits(planner: MotionPlanner, q_capture: np.ndarray,
                                                    point: str) -> None:
    x, y = planner.cell.points[point]
    others = [(f"cube {p}", *planner.cell.points[p], 0.2) for p in planner.cell.points if p != point]
    obs = planner.obstacles(others)
    pick = planner.plan_pick(q_capture, x, y, math.radians(37), obs)
    for pad in planner.cell.pads:
        place = planner.plan_place(pick.trajectory.end, pad, obs)
        back = planner.plan_to(place.trajectory.end, q_capture, obs)
        for m in (pick, place, back):
            rep = check_limits(m.trajectory, planner.vmax, planner.amax)
            assert rep.ok, (m.name, rep)
            assert m.duration_s >= m.lower_bound_s * 0.998
            assert np.all(m.trajectory.qd[-1] == 0)
        T = planner.kin.T_tool_to_base(place.trajectory.end)
        assert planner.cell.pads[pad].area.contains(T[0, 3], T[1, 3], margin=planner.cell.cube.edge / 2)
        assert place.tool_after == "release" and place.tool_s == planner.cell.tool.actuation_time


def test_a_release_on_an_empty_pad_is_near_the_pads_best(planner: MotionPlanner, q_capture: np.ndarray) -> None:
    """On an empty pad the place goes where the task's best bound would release, up to the pad's edge margin:
    its bound is within 25 ms of the least bound over releases anywhere on the pad (collisions ignored,
    :func:`release_places`), and the cube's footprint stays ``PAD_SLOT_MARGIN`` inside the pad's edges.
    (With places at most 3 cm from a pad's centre, as before 2026-12-20, the gaps were 28-58 ms.)"""
    cell = planner.cell
    stops = _Stops(planner)
    best = {pad: release_places(planner, pad, q_capture).q for pad in cell.pads}
    obs = planner.obstacles()
    for point in "ABCDE":
        q_grasp = planner.plan_pick(q_capture, *cell.points[point], math.radians(37), obs).trajectory.end
        for pad, p in cell.pads.items():
            place = planner.plan_place(q_grasp, pad, obs)
            least = float(stops.last_release(q_grasp[None, :], best[pad])[0])
            assert least <= place.lower_bound_s <= least + 0.025, (point, pad)
            T = planner.kin.T_tool_to_base(place.trajectory.end)
            assert p.area.contains(T[0, 3], T[1, 3], margin=cell.cube.edge / 2 + PAD_SLOT_MARGIN - 1e-6), (point, pad)


def test_a_place_does_not_depend_on_the_places_planned_before() -> None:
    """A pad's places are solved once per planner (their IK does not depend on the start): a planner that has
    placed from one grasp plans the place from another as a fresh planner does (up to the IK's tolerance: the
    remembered solutions were solved from another seed)."""
    cell = load_cell()
    used, fresh = MotionPlanner(cell), MotionPlanner(cell)
    q_cap = used.capture_configuration()
    for point in "AD":
        q_grasp = used.plan_pick(q_cap, *cell.points[point], 0.4).trajectory.end
        a = used.plan_place(q_grasp, "green")
    b = fresh.plan_place(q_grasp, "green")
    assert a.duration_s == pytest.approx(b.duration_s, abs=1e-5) and a.route == b.route
    np.testing.assert_allclose(a.trajectory.end, b.trajectory.end, atol=1e-5)


def test_blocked_path_is_replanned(planner: MotionPlanner, q_capture: np.ndarray) -> None:
    x, y = planner.cell.points["C"]
    pick = planner.plan_pick(q_capture, x, y, 0.0)
    free = planner.plan_place(pick.trajectory.end, "red")
    assert free.route.startswith("direct")  # (its lift and descent may lean)
    wall = Obstacle("wall", (0.15, -0.17, 0.04), (0.14, 0.02, 0.08))  # between C and the red pad, 8 cm high
    obs = planner.obstacles(extra=[wall])
    blocked = planner.plan_place(pick.trajectory.end, "red", obs)
    assert not blocked.route.startswith("direct")
    from wsort.motion.arm_collision import carried_cube
    from wsort.motion.collision import CollisionScene
    scene = CollisionScene(planner.arm, obs, carried_cube(planner.cell.cube.edge, planner.z_grasp))
    assert scene.first_collision(blocked.trajectory.q) is None  # every sample of the trajectory is free
    assert check_limits(blocked.trajectory, planner.vmax, planner.amax).ok


def test_unreachable_cube_names_the_target(planner: MotionPlanner, q_capture: np.ndarray) -> None:
    with pytest.raises(UnreachableError, match=r"grasp of cube at \(0\.900"):
        planner.plan_pick(q_capture, 0.9, 0.0, 0.0)


def test_stop_and_go_baseline_is_slower(q_capture: np.ndarray) -> None:
    cell = load_cell()
    fast, slow = MotionPlanner(cell), MotionPlanner(cell, PlannerOptions(stop_at_waypoints=True))
    x, y = cell.points["A"]
    a, b = fast.plan_pick(q_capture, x, y, 0.0), slow.plan_pick(q_capture, x, y, 0.0)
    assert a.duration_s < b.duration_s
    assert check_limits(b.trajectory, slow.vmax, slow.amax).ok


def test_a_slot_passed_over_as_blocked_has_no_free_goal(planner: MotionPlanner, q_capture: np.ndarray) -> None:
    """The occupied-slot shortcut of plan_place is conservative: wherever it says blocked, every goal of the
    slot (every IK branch and wrist turn) collides with a placed cube."""
    cell = planner.cell
    x, y = cell.points["E"]
    q_grasp = planner.plan_pick(q_capture, x, y, 0.3).trajectory.end
    rng = np.random.default_rng(3)
    blocked = free = 0
    for pad in cell.pads.values():
        cx, cy = pad.area.center
        for _ in range(12):
            placed = [cube_obstacle(f"placed {k}", cx + rng.uniform(-0.05, 0.05), cy + rng.uniform(-0.05, 0.05),
                                    rng.uniform(-1, 1), cell.cube.edge, PLACED_CUBE_MARGIN, cell.pad_thickness)
                      for k in range(2)]
            obs = planner.obstacles([], placed)
            scene = CollisionScene(planner.arm, obs, planner._carried)
            sx, sy = cx + rng.uniform(-0.03, 0.03), cy + rng.uniform(-0.03, 0.03)
            if not planner._slot_blocked(sx, sy, obs):
                free += 1
                continue
            blocked += 1
            wrists = [wrap_angle(q_grasp[5] + d) for d in PLACE_WRIST_TURNS]
            try:
                goals = planner._candidates(q_grasp, sx, sy, planner.z_release, None, "slot", wrists)
            except UnreachableError:
                continue
            assert all(scene.in_collision(c.q_goal) for c in goals), (sx, sy)
    assert blocked > 5 and free > 5  # both outcomes were exercised


def test_a_grasp_whose_goal_collides_is_dropped_not_re_routed(monkeypatch: pytest.MonkeyPatch) -> None:
    """A grasp's goal is checked with its path (the walk starts there). When it collides, every route of that
    candidate ends there too: the search drops it rather than lengthening its straight parts. The case (the
    Panda, random 25, from a release): the five best grasps put a finger on the neighbour; their route changes
    used up the 40 checks, every fallback failed, and the loop deferred the cube and pushed its neighbour."""
    pl = MotionPlanner(load_cell(robot="panda"))
    q_start = np.array([-1.7649336784243386, 1.6025271880610454, 1.3411736728879826, -2.1590474101795243,
                        -1.7263541884799425, 1.7433022694357792, -1.7685224841644767])
    obstacles = pl.obstacles([("red cube", 0.18209410489155403, -0.11576820667612524, 0.5778070193002404)])
    goals_hit: list[tuple[float, ...]] = []
    check = CollisionScene.check_path

    def recording(self: CollisionScene, path, s_end, *args, **kwargs):  # type: ignore[no-untyped-def]
        out = check(self, path, s_end, *args, **kwargs)
        if not out.free and out.s >= s_end:
            goals_hit.append(tuple(np.round(path(np.array([s_end]))[0], 9)))
        return out

    monkeypatch.setattr(CollisionScene, "check_path", recording)
    move = pl.plan_pick(q_start, 0.16448168432901306, -0.07118272272692819, 1.5707732520163633, obstacles,
                        released=(0.15599998060461434, -0.21399999172452058, -0.1764211304634312))
    assert goals_hit, "the case no longer has a colliding grasp goal: it tests nothing"
    assert len(goals_hit) == len(set(goals_hit))  # each colliding goal checked once
    assert check_limits(move.trajectory, pl.vmax, pl.amax).ok


@pytest.mark.parametrize("robot", ["wx250s", "ur5", "iiwa14", "panda"])
def test_any_yaw_goals_are_where_their_forward_kinematics_puts_the_tool(robot: str) -> None:
    """A place's goals at any yaw are one verified IK solution per branch turned by the yaw joint (its other
    values are not solved again): each goal's tool is at the place, points down, at the yaw it is listed with, and
    the goals of all slots solved at once are those of each slot solved alone, in the same order."""
    planner = MotionPlanner(load_cell(robot=robot))
    q = planner.capture_configuration()
    pad = next(iter(planner.cell.pads.values())).area
    slots = [(pad.center[0] + dx, pad.center[1] + dy) for dx in (-0.025, 0.0, 0.025) for dy in (-0.02, 0.0, 0.02)]
    wrists = planner._free_wrists(q)
    batch = planner._any_yaw_goals(q, slots, planner.z_release, wrists, lambda p: "slot")
    n = 0
    for (sx, sy), got in zip(slots, batch, strict=True):
        assert not isinstance(got, UnreachableError)
        assert np.all(np.diff(got.lb) >= 0)
        alone = planner._candidates(q, sx, sy, planner.z_release, None, "slot", wrists)
        np.testing.assert_array_equal(np.array([c.q_goal for c in alone]), got.q)
        for qg, yaw in zip(got.q, got.yaw, strict=True):
            T = planner.kin.T_tool_to_base(qg)
            assert np.linalg.norm(T[:3, 3] - (sx, sy, planner.z_release)) < 1e-5
            assert planner.kin.points_down(T, 1e-4)
            assert abs(wrap_angle(planner.kin.yaw_of(T) - yaw)) < 1e-9
            n += 1
    assert n >= len(slots) * len(wrists)  # every wrist turn on at least one branch
