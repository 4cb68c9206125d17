"""Singulation pushes (issue 20): cubes that block each other are pushed apart, then sorted.

The geometry and the planned moves are checked against the planner's own models (no physics); the scenes
``pair`` (two red cubes touching side by side) and ``L`` (three cubes touching in an L) are sorted in physics,
with no arm contact but the intended push and grasp contacts (the contact audit), through the command line.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.config import Cell
from wsort.motion.best_bound import PushStops, Target, _Stops, best_bound
from wsort.motion.collision import CollisionScene, cube_obstacle
from wsort.motion.limits import check_limits, lower_bound
from wsort.motion.planner import MotionPlanner
from wsort.motion.push import PUSH_LINE_TOL, PUSH_STANDOFF
from wsort.motion.release_grid import release_places
from wsort.sim.episode import run_sort
from wsort.sort.singulate import CROWDED_GAP, Singulator, footprint, gap
from wsort.vision import Detection

EDGE = 0.02


@pytest.fixture(scope="module")
def planner(cell: Cell) -> MotionPlanner:
    return MotionPlanner(cell)


def _det(color: str, x: float, y: float, yaw_deg: float = 0.0) -> Detection:
    return Detection(color, 0.0, 0.0, 400.0, yaw_deg, (x, y))


def _singulator(cell: Cell, planner: MotionPlanner) -> Singulator:
    def obstacles(others, margin):  # the loop's model: table, pads, the other cubes inflated
        m = planner.options.inflation if margin is None else margin
        return planner.obstacles((), extra=[cube_obstacle(d.color, *d.table_xy, math.radians(d.yaw_deg), EDGE, m)
                                            for d in others])

    return Singulator(cell, lambda: planner, obstacles)


def test_footprint_gaps_match_the_geometry() -> None:
    a = footprint((0.0, 0.0), 0.0, EDGE)
    assert gap(a, footprint((0.02, 0.0), 0.0, EDGE)) == pytest.approx(0.0, abs=1e-12)  # touching
    assert gap(a, footprint((0.035, 0.0), 0.0, EDGE)) == pytest.approx(0.015)
    assert gap(a, footprint((0.015, 0.0), 0.0, EDGE)) == pytest.approx(-0.005)  # 5 mm overlap
    # a cube turned 45 deg points a corner at the other: its corner is edge / sqrt(2) from its centre
    assert gap(a, footprint((0.05, 0.0), math.pi / 4, EDGE)) == pytest.approx(0.05 - 0.01 - 0.01 * math.sqrt(2))
    # corner to corner, diagonally
    assert gap(a, footprint((0.03, 0.03), 0.0, EDGE)) == pytest.approx(math.hypot(0.01, 0.01))


def test_touching_cubes_are_crowded_and_apart_ones_are_not(cell: Cell, planner: MotionPlanner) -> None:
    s = _singulator(cell, planner)
    a, b = _det("red", 0.22, -0.01), _det("red", 0.22, 0.0102)
    assert s.crowding(a, [a, b]) is b
    far = _det("red", 0.22, 0.01 + EDGE / 2 + CROWDED_GAP + 0.001 + EDGE / 2)
    assert s.crowding(a, [a, far]) is None
    with pytest.raises(Exception, match="touches the red cube"):
        s.check_room(a, [b])


def test_a_planned_push_is_straight_timed_and_clear_of_the_neighbour(cell: Cell, planner: MotionPlanner) -> None:
    s = _singulator(cell, planner)
    a, b = _det("red", 0.22, -0.01), _det("red", 0.22, 0.01)
    q = planner.capture_configuration()
    push = s.plan(q, q, [a, b], [a, b], [None, 0.005, 0.003])
    assert push is not None
    m = push.moves
    d = np.array([math.cos(m.direction), math.sin(m.direction)])
    # along a face normal of the cube (yaw 0: a multiple of 90 deg)
    assert min(abs(math.remainder(m.direction, math.pi / 2)), 1.0) < 1e-9
    # the cube ends apart from its neighbour and graspable there, inside the recognition area
    other = b if push.target is a else a
    moved = _det(push.target.color, *m.cube_to)
    assert gap(footprint(m.cube_to, 0.0, EDGE), footprint(other.table_xy, 0.0, EDGE)) >= CROWDED_GAP
    assert s.graspable(q, moved, [moved, other])
    assert cell.recognition_area.contains(*m.cube_to, 0.02)
    # the stroke: a straight horizontal line of PUSH_STANDOFF + distance along d at the pushing height
    kin = planner.kin
    p0, p1 = (kin.T_tool_to_base(m.stroke.trajectory.q[i])[:3, 3] for i in (0, -1))
    assert np.dot(p1[:2] - p0[:2], d) == pytest.approx(PUSH_STANDOFF + m.distance, abs=1e-4)
    for p in kin.tool_positions(m.stroke.trajectory.q[::5]):
        u = np.dot(p - p0, p1 - p0) / np.dot(p1 - p0, p1 - p0)
        assert np.linalg.norm(p - (p0 + u * (p1 - p0))) <= PUSH_LINE_TOL + 1e-6
    # every move within the joint limits, starting where the last one ended, back at the capture pose
    moves = [m.approach, m.stroke, push.leave]
    for mv in moves:
        assert check_limits(mv.trajectory, planner.vmax, planner.amax).ok
    for x, y in zip(moves, moves[1:], strict=False):
        assert np.allclose(x.trajectory.end, y.trajectory.start)
    assert np.allclose(push.leave.trajectory.end, q)
    # the stroke never touches the neighbour (not inflated at all), sampled at every step
    scene = CollisionScene(planner.arm, planner.obstacles((), extra=[cube_obstacle("n", *other.table_xy, 0.0, EDGE, 0.0)]))
    assert scene.first_collision(m.stroke.trajectory.q) is None


def test_pushes_end_inside_the_recognition_area(cell: Cell, planner: MotionPlanner) -> None:
    """A cube near an edge of the recognition area is pushed only toward its inside (the camera must see it)."""
    s = _singulator(cell, planner)
    area = cell.recognition_area
    corner = _det("red", area.x[0] + 0.012, 0.0)
    q = planner.capture_configuration()
    cands = s._candidates(q, [corner], [corner])
    assert cands
    for _frees, dist, _d, phi in cands:
        end = np.asarray(corner.table_xy) + dist * np.array([math.cos(phi), math.sin(phi)])
        assert area.contains(*end, 0.02)
        assert math.cos(phi) > 0.5  # inward: +x


def test_a_null_push_leaves_the_best_bound_and_a_real_one_adds_its_stops(planner: MotionPlanner) -> None:
    q0 = planner.capture_configuration()
    targets = [Target(0.22, -0.03, 0.0, "red"), Target(0.25, 0.05, 0.3, "blue")]
    base = best_bound(planner, q0, targets)
    null = best_bound(planner, q0, targets, pushes=[PushStops(np.array([q0, q0, q0]), 0)])
    assert null.seconds == pytest.approx(base.seconds, abs=1e-9)
    # one target pushed by a push whose stops are the grasp pose's configuration and the capture pose
    g = planner.grasp_goals(q0, 0.20, -0.03, None, 0.0)[0]
    stops = np.array([g, g, q0])
    one = best_bound(planner, q0, targets[:1], pushes=[PushStops(stops, 0)])
    st = _Stops(planner)
    G = planner.grasp_goals(q0, 0.22, -0.03, None, 0.0)
    R = release_places(planner, "red", q0).q
    v, a = planner.vmax, planner.amax
    inner = lower_bound(q0, g, v, a) + lower_bound(g, g, v, a) + lower_bound(g, q0, v, a)
    expect = inner + float(np.min([lower_bound(q0, gg, v, a) for gg in G] + st.last_release(G, R)))
    assert one.seconds == pytest.approx(expect + 2 * planner.cell.tool.actuation_time, abs=1e-9)
    both = best_bound(planner, q0, targets, pushes=[PushStops(stops, 0)])
    assert both.seconds >= base.seconds - 1e-9
    order = list(both.order)
    assert order.index(2) < order.index(0) and order[-1] != 2  # the push before its cube; a pick last


def test_touching_pair_is_pushed_apart_and_sorted_without_other_contact(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "results.yaml"
    r = run_cli("sort", "--scenario", "pair", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and doc["collisions"] == []
    assert len(doc["pushes"]) >= 1
    for p in doc["pushes"]:
        assert p["color"] == "red" and p["to_measured"] is not None
        assert math.dist(p["to_measured"], p["to_planned"]) < 0.004  # re-detected where it was pushed to
        assert math.dist(p["to_physics"], p["to_planned"]) < 0.004  # and physics agrees
        assert math.dist(p["from"], p["to_planned"]) == pytest.approx(p["distance_mm"] / 1000, abs=1e-4)
    stories = sorted(c["summary"] for c in doc["cubes"])
    assert all(c["fate"] == "sorted" for c in doc["cubes"])
    assert sum(c["pushes"] for c in doc["cubes"]) == len(doc["pushes"])
    assert any(s.startswith("pushed") and s.endswith("then sorted") for s in stories)
    # the pushes count in the task time and both bounds: the best bound includes the push's stops
    assert 0 < doc["lower_bound_best_s"] <= doc["task_time_s"] and doc["lower_bound_s"] <= doc["task_time_s"]
    assert doc["max_acceleration_ratio"] <= 1.05 and doc["max_velocity_ratio"] <= 1.02
    assert "pushed the red cube" in r.output


def test_three_cubes_in_an_l_are_sorted_through_pushes(cell: Cell) -> None:
    res = run_sort(cell, "L")
    assert res.success, res.skipped
    assert res.collisions == ()
    assert len(res.pushes) >= 1 and all(f.fate == "sorted" for f in res.fates)
    assert len(res.fates) == 3 and sum(f.pushes for f in res.fates) == len(res.pushes)
    assert res.max_acceleration_ratio <= 1.05 and res.max_velocity_ratio <= 1.02


def test_the_audit_flags_a_push_it_was_not_told_of(cell: Cell, monkeypatch: pytest.MonkeyPatch) -> None:
    """The audit accepts the push only because scoring tells it which cube the loop meant to push."""
    from wsort.sim.scoring import ContactAudit

    monkeypatch.setattr(ContactAudit, "begin_push", lambda self, body: None)
    res = run_sort(cell, "pair")
    assert res.pushes and res.collisions  # the same push, now a violation


def test_without_pushes_a_deadlock_is_skipped(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "pair", "--max-pushes", "0", "--out", out)
    assert r.exit_code == 1, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["pushes"] == [] and doc["collisions"] == []
    assert [c["fate"] for c in doc["cubes"]].count("skipped") >= 1
    assert all("touches the red cube" in c["detail"] for c in doc["cubes"] if c["fate"] == "skipped")


def test_a_suction_cup_does_not_push_and_says_so(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "iiwa14", "--scenario", "pair", "--out", out)
    assert r.exit_code == 1, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["pushes"] == [] and doc["collisions"] == []
    assert any("the suction tool does not push" in e["message"] for e in doc["events"])
    assert [c["fate"] for c in doc["cubes"]] == ["skipped", "skipped"]  # both reported, each with its reason
    assert len(doc["skipped"]) == 2
