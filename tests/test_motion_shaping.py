"""Path shaping: ruckig profiles evaluated in closed form, vertical parts, shaped paths timed by TOPP-RA."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from ruckig import InputParameter, Ruckig
from ruckig import Trajectory as RuckigTrajectory

from wsort.config import load_cell
from wsort.errors import PlanningError
from wsort.motion.limits import check_limits
from wsort.motion.planner import MotionPlanner, PlannerOptions
from wsort.motion.shaping import ShapedPath, ruckig_segment, vertical_part
from wsort.motion.timing import time_geometric_path

V = np.full(6, 1.5)  # [rad/s]
A = np.full(6, 3.0)  # [rad/s^2]


def _random_state(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    return rng.uniform(-2, 2, 6), rng.uniform(-0.8, 0.8, 6)


@pytest.mark.parametrize("seed", range(5))
def test_segment_matches_ruckig_at_every_time(seed: int) -> None:
    rng = np.random.default_rng(seed)
    (p0, v0), (p1, v1) = _random_state(rng), _random_state(rng)
    seg = ruckig_segment(p0, v0, p1, v1, V, A)
    inp = InputParameter(6)
    inp.current_position, inp.current_velocity, inp.current_acceleration = list(p0), list(v0), [0.0] * 6
    inp.target_position, inp.target_velocity, inp.target_acceleration = list(p1), list(v1), [0.0] * 6
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(V), list(A), [math.inf] * 6
    ref = RuckigTrajectory(6)
    Ruckig(6).calculate(inp, ref)
    assert seg.duration == pytest.approx(ref.duration, abs=1e-12)
    ts = np.linspace(0.0, seg.duration, 97)
    got = [seg.evaluate(ts, k) for k in range(3)]
    for i, t in enumerate(ts):
        p, v, a = ref.at_time(float(t))
        np.testing.assert_allclose(got[0][i], p, atol=1e-9)
        np.testing.assert_allclose(got[1][i], v, atol=1e-9)
        if not np.any(np.isclose(t, seg.knots(), atol=1e-9)):  # accelerations step at the knots
            np.testing.assert_allclose(got[2][i], a, atol=1e-9)
    np.testing.assert_allclose(got[0][-1], p1, atol=1e-9)
    np.testing.assert_allclose(got[1][0], v0, atol=1e-9)
    assert np.all(np.abs(got[1]) <= V + 1e-9) and np.all(np.abs(got[2]) <= A + 1e-9)


def test_a_boundary_state_beyond_the_limits_is_an_error() -> None:
    with pytest.raises(PlanningError):
        ruckig_segment(np.zeros(6), np.full(6, 3.0), np.ones(6), np.zeros(6), V, A)


def test_vertical_part_through_its_three_configurations_within_limits() -> None:
    q0 = np.array([0.1, -0.2, 0.9, 0.0, 0.7, 0.3])
    qm = q0 + np.array([0.0, -0.010, -0.003, 0.0, 0.013, 0.0])
    q1 = q0 + np.array([0.0, -0.021, -0.0055, 0.0, 0.0265, 0.0])
    part = vertical_part(q0, qm, q1, 0.004, V, A)
    t_mid = math.sqrt(2 * 0.002 / part.accel)  # z = h / 2
    np.testing.assert_allclose(part.evaluate(np.array([0.0]), 0)[0], q0, atol=1e-12)
    np.testing.assert_allclose(part.evaluate(np.array([t_mid]), 0)[0], qm, atol=1e-12)
    np.testing.assert_allclose(part.evaluate(np.array([part.duration]), 0)[0], q1, atol=1e-12)
    np.testing.assert_allclose(part.evaluate(np.array([part.duration]), 1)[0], part.qd_top, atol=1e-12)
    ts = np.linspace(0.0, part.duration, 200)
    qdd = part.evaluate(ts, 2)
    assert np.all(np.abs(qdd) <= A * (1 + 1e-9))
    assert np.max(np.abs(qdd) / A) > 0.95  # as fast as the limits allow (the bound is conservative)
    np.testing.assert_allclose(part.evaluate(np.array([0.0]), 1)[0], 0.0)  # from rest


@pytest.fixture(scope="module")
def planner() -> MotionPlanner:
    return MotionPlanner(load_cell())


def _place_from(planner: MotionPlanner, point: str) -> tuple[np.ndarray, object]:
    x, y = planner.cell.points[point]
    pick = planner.plan_pick(planner.capture_configuration(), x, y, 0.0)
    return pick.trajectory.end, planner.plan_place(pick.trajectory.end, "red")


def test_shaped_path_is_c1_and_timed_by_toppra_no_slower_than_its_design(planner: MotionPlanner) -> None:
    q_grasp, place = _place_from(planner, "C")
    lift = planner._vertical(q_grasp, 0.003)
    q_goal = place.trajectory.end
    drop = planner._vertical(q_goal, 0.003)
    path = ShapedPath([ruckig_segment(lift.q_top, lift.qd_top, drop.q_top, -drop.qd_top, planner.vmax,
                                      planner.amax)], lift, drop)
    edges = [lift.duration, path.duration - drop.duration]
    for e in edges:
        for order in (0, 1):
            np.testing.assert_allclose(path(e - 1e-9, order), path(e + 1e-9, order), atol=1e-6)
    np.testing.assert_allclose(path(0.0), q_grasp, atol=1e-12)
    np.testing.assert_allclose(path(path.duration), q_goal, atol=1e-12)
    traj = time_geometric_path(path, planner.vmax, planner.amax, planner.rate_hz)
    assert check_limits(traj, planner.vmax, planner.amax).ok
    assert traj.duration <= path.duration * 1.01  # TOPP-RA keeps (nearly) the design's time
    assert np.all(traj.qd[0] == 0) and np.all(traj.qd[-1] == 0)



def _via_path(planner: MotionPlanner) -> ShapedPath:
    """A place's vertical parts joined by two ruckig segments through a via state."""
    q_grasp, place = _place_from(planner, "C")
    lift, drop = planner._vertical(q_grasp, 0.003), planner._vertical(place.trajectory.end, 0.005)
    q_via = (lift.q_top + drop.q_top) / 2 + 0.1
    zero = np.zeros_like(q_via)
    return ShapedPath([ruckig_segment(lift.q_top, lift.qd_top, q_via, zero, planner.vmax, planner.amax),
                       ruckig_segment(q_via, zero, drop.q_top, -drop.qd_top, planner.vmax, planner.amax)], lift, drop)


def test_shaped_path_gives_the_same_numbers_at_sorted_shuffled_and_single_positions(planner: MotionPlanner) -> None:
    """Its ways of evaluating (runs of sorted positions, masks, one position, three orders at once) agree
    bit for bit."""
    path = _via_path(planner)
    s = np.concatenate([np.linspace(-0.1, path.duration + 0.1, 301), path._edges, path._edges + 1e-12])
    s.sort()
    shuffled = np.random.default_rng(0).permutation(len(s))
    for order in (0, 1, 2):
        ref = path(s, order)
        assert np.array_equal(path(s[shuffled], order), ref[shuffled])
        assert np.array_equal(np.array([path(float(x), order) for x in s]), ref)
        assert np.array_equal(path.derivatives(s)[order], ref)
        assert np.array_equal(path.derivatives(s[shuffled])[order], ref[shuffled])


def test_gridpoints_are_linspaces_between_the_merged_knots(planner: MotionPlanner) -> None:
    """The vectorised grid is np.linspace between consecutive kept knots, bit for bit."""
    from wsort.motion.constants import GRID_POINTS, GRID_POINTS_PER_LINE

    path = _via_path(planner)
    g = path.gridpoints()
    knots = [k for k in np.unique(np.concatenate([path._edges] + [o + seg.knots() for o, seg in
                                  zip(path._edges[1:], path.segments, strict=False)])) if k in g]
    ref = [np.array([0.0])]
    for a, b in itertools.pairwise(knots):
        k = max(2 if b - a < 0.05 * path.duration else GRID_POINTS_PER_LINE, round(GRID_POINTS * (b - a) / path.duration))
        ref.append(np.linspace(a, b, k + 1)[1:])
    assert np.array_equal(g, np.concatenate(ref))

def test_place_lifts_and_descends_straight_with_the_waist_still() -> None:
    """Measured on the timed samples: the lowest 3 mm at both ends stay on the vertical line (1 mm), with the
    straight parts vertical only (``straight_lean=0``, ``carry_straight_lean=0``)."""
    planner = MotionPlanner(load_cell(), PlannerOptions(straight_lean=0.0, carry_straight_lean=0.0))
    _q, place = _place_from(planner, "C")
    traj = place.trajectory
    kin = planner.kin
    for samples in (traj.q, traj.q[::-1]):
        p_stop = kin.T_tool_to_base(samples[0])[:3, 3]
        checked = 0
        for q in samples:
            p = kin.T_tool_to_base(q)[:3, 3]
            if p[2] - p_stop[2] > planner.options.lift_straight - 1e-6:
                break
            assert math.hypot(p[0] - p_stop[0], p[1] - p_stop[1]) <= 1e-3
            checked += 1
        assert checked >= 3
    assert place.route == "direct"


def test_a_contact_changes_the_route_where_it_was() -> None:
    from wsort.motion import constants as K
    from wsort.motion.shaped_search import Route

    r = Route(0.003, 0.003, 0.05)
    end = {(x.start, x.end, x.transfer_z, x.via_at) for x in r.successors("end", (0.08, 0.12))}
    assert end == {(0.003, K.STRAIGHT_HEIGHTS[0], 0.05, 0.5), (0.003, 0.003, 0.05, 0.6)}
    start = {(x.start, x.end, x.transfer_z, x.via_at) for x in r.successors("start", (0.08, 0.12))}
    assert start == {(K.STRAIGHT_HEIGHTS[0], 0.003, 0.05, 0.5), (0.003, 0.003, 0.05, 0.4)}
    (mid,) = r.successors("middle", (0.08, 0.12))
    assert (mid.transfer_z, mid.name) == (0.08, "straight start 3 mm, end 3 mm, over 0.08 m at 0.50")
    free_end = Route(0.003, None, 0.05)  # a move ending at the capture pose has no straight end
    assert [x.via_at for x in free_end.successors("end", (0.08,))] == [0.6]
    last = Route(0.003, 0.003, 0.12, changes=K.ROUTE_CHANGES)
    assert last.successors("middle", (0.08, 0.12)) == []


def test_leaning_straight_parts_lie_on_their_line_toward_the_other_end(planner: MotionPlanner) -> None:
    """Picks from a release near the table: when the search chose a leaning variant, every timed sample of the
    retreat from the released cube and of the descent onto the next lies within 1 mm of a line through its stop
    that leans at most ``approach_lean``, only along the fingers' faces (square to the closing axis at that
    stop: the open fingers never move toward the faces of the cube between them); the descent leans in some."""
    from wsort.motion.constants import VERTICAL_TOL

    kin, lean = planner.kin, planner.options.approach_lean
    leaned = {"retreat": 0, "descent": 0}
    for a, b in (("A", "C"), ("B", "D"), ("C", "E"), ("D", "A"), ("E", "B")):
        _q, place = _place_from(planner, a)
        bx, by = planner.cell.points[b]
        released = (place.tool_target[0], place.tool_target[1], place.tool_target[3])
        pick = planner.plan_pick(place.trajectory.end, bx, by, 0.0, released=released)
        q = pick.trajectory.q
        for what, samples, h in (("retreat", q, planner.options.retreat_straight),
                                 ("descent", q[::-1], planner.options.approach_straight)):
            ps = kin.tool_positions(samples)
            up = ps[:, 2] - ps[0, 2]
            part = ps[: int(np.argmax(up > h - 1e-6))]  # the stop up to the part's top
            assert len(part) >= 3
            side = part[-1, :2] - part[0, :2]
            slope = float(np.linalg.norm(side)) / (part[-1, 2] - part[0, 2])
            if "leaning" not in pick.route or slope < 0.01:
                assert max(np.linalg.norm(p[:2] - part[0, :2]) for p in part) <= VERTICAL_TOL
                continue
            leaned[what] += 1
            assert slope <= lean + 0.1, (what, slope)
            direction = side / np.linalg.norm(side)
            for p in part[1:]:  # on the line through the stop along side / rise
                off = p[:2] - part[0, :2] - direction * slope * (p[2] - part[0, 2])
                assert np.linalg.norm(off) <= VERTICAL_TOL
            closing = kin.T_tool_to_base(samples[0])[:3, :3] @ kin.reference  # at this part's stop
            assert abs(float(direction @ closing[:2])) / float(np.linalg.norm(closing[:2])) < 0.02, what
    assert leaned["descent"] >= 1, leaned


def test_a_suction_cups_pick_leans_only_its_retreat_in_any_direction() -> None:
    """A suction cup has no faces to slide past: its pick's only leaning variant is the retreat's cone."""
    from wsort.motion.shaped_search import Lean

    planner = MotionPlanner(load_cell(robot="iiwa14"))
    assert planner._pick_leans() == [Lean(planner.options.straight_lean, 0.0)]


def test_a_place_leans_its_lift_and_descent_by_the_carrying_lean(planner: MotionPlanner) -> None:
    """Places from A-E onto every pad: when the search chose the leaning variant, every timed sample of the lift
    and of the descent onto the pad lies within 1 mm of the line through its stop that leans
    ``carry_straight_lean`` (not ``straight_lean``) toward the other end, and the cube still rises first."""
    from wsort.motion.constants import VERTICAL_TOL

    kin, lean = planner.kin, planner.options.carry_straight_lean
    assert lean != planner.options.straight_lean
    leaned = 0
    for a in "ABCDE":
        for pad in planner.cell.pads:
            q_grasp = planner.plan_pick(planner.capture_configuration(), *planner.cell.points[a], 0.0).trajectory.end
            place = planner.plan_place(q_grasp, pad)
            if "leaning" not in place.route:
                continue
            q = place.trajectory.q
            for samples, h in ((q, planner.options.lift_straight), (q[::-1], planner.options.release_straight)):
                ps = kin.tool_positions(samples)
                up = ps[:, 2] - ps[0, 2]
                part = ps[: int(np.argmax(up > h - 1e-6))]
                assert len(part) >= 3
                side = part[-1, :2] - part[0, :2]
                slope = float(np.linalg.norm(side)) / (part[-1, 2] - part[0, 2])
                if slope < 0.01:  # this end stayed vertical
                    continue
                leaned += 1
                assert 0.5 * lean <= slope <= lean + 0.1, (a, pad, slope)
                direction = side / np.linalg.norm(side)
                for p in part[1:]:
                    off = p[:2] - part[0, :2] - direction * slope * (p[2] - part[0, 2])
                    assert np.linalg.norm(off) <= VERTICAL_TOL
                assert np.all(np.diff(up[: len(part)]) >= -1e-9)  # rising from the stop all the way up
    assert leaned >= 5


def test_no_lean_means_no_leaning_route() -> None:
    planner = MotionPlanner(load_cell(), PlannerOptions(straight_lean=0.0, carry_straight_lean=0.0))
    for point in "ABCDE":
        _q, place = _place_from(planner, point)
        assert "leaning" not in place.route


# A pick the sorting loop planned in `wsort sort --scenario random --seed 11` (at 20ee228): from a release on the
# green pad to a cube at (0.181, 0.099) m, the cube released before it on the pad. Its winning route leans; TOPP-RA's
# samples on the leaning path exceeded the acceleration limits between gridpoints, its retry scaled them to 0.46,
# and the pick took 2.12 s where its own design takes 1.38 s.
RANDOM_11_START = [7.441836464597703e-11, 0.5862923400565795, -0.09337711714449079, 1.4248545107106651e-06,
                   1.0778828772572224, -0.26321141292642014]


def _random_11_pick(planner: MotionPlanner) -> object:
    from wsort.motion.collision import Obstacle

    placed = Obstacle("green cube released at (0.370, 0.000)", (0.37, 0.0, 0.011), (0.03, 0.03, 0.03), 0.045741299341389194)
    return planner.plan_pick(np.array(RANDOM_11_START), 0.18067281918412753, 0.0992441101282237, 0.1099828598704542,
                             [*planner.obstacles(), placed], released=(0.4, 0.0, 0.2632112880707771))


def test_a_shaped_path_is_timed_by_its_design_when_toppra_is_slower(monkeypatch: pytest.MonkeyPatch) -> None:
    from wsort.motion import constants as K

    # the released cube's margin of 20ee228 (3 mm; 4 mm since 2026-12-20, where this pick no longer leans), and its
    # vertical descent onto the cube (it leans along the fingers' faces since 2026-12-20, and then TOPP-RA is kept)
    monkeypatch.setattr(K, "RELEASED_MARGIN", 0.003)
    planner = MotionPlanner(load_cell(), PlannerOptions(approach_lean=0.0))
    move = _random_11_pick(planner)
    assert move.timing == "design" and "leaning" in move.route
    assert move.duration_s < 1.45  # TOPP-RA's timing of the same path: 2.12 s
    assert move.duration_s < 1.25 * move.lower_bound_s
    assert check_limits(move.trajectory, planner.vmax, planner.amax).ok


def test_toppra_timing_is_kept_unless_the_design_is_faster(planner: MotionPlanner,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """The choice itself, both ways: TOPP-RA's timing stretched by 10 % loses to the design; shortened by
    10 % (a valid timing faster than the design), it wins."""
    from wsort.motion import shaped_search
    from wsort.motion.trajectory import Trajectory

    true_timing = shaped_search.time_geometric_path
    x, y = planner.cell.points["C"]
    plain = planner.plan_pick(planner.capture_configuration(), x, y, 0.0)
    assert plain.timing == "toppra"
    for stretch, expected in ((1.1, "design"), (1 / 1.1, "toppra")):
        def scaled(path: object, vmax: np.ndarray, amax: np.ndarray, rate_hz: float, k: float = stretch) -> Trajectory:
            t = true_timing(path, vmax, amax, rate_hz)  # type: ignore[arg-type]
            return Trajectory(t.t * k, t.q, t.qd / k, t.qdd / k**2)

        monkeypatch.setattr(shaped_search, "time_geometric_path", scaled)
        move = planner.plan_pick(planner.capture_configuration(), x, y, 0.0)
        assert move.timing == expected
        want = plain.duration_s if expected == "design" else plain.duration_s * stretch  # the design ~ TOPP-RA's
        assert move.duration_s == pytest.approx(want, rel=0.01)


def test_a_place_carrying_a_cube_starts_its_transfer_lower_than_a_pick() -> None:
    """A place's first route rises to ``carry_clear_height`` (an inflated cube's top), a pick's to
    ``clear_height``: the picks are the same either way; the places from A-E onto every pad are no slower at
    the lower height, and onto the green pad (its moves cross the table's middle low) 0.13-0.3 s faster each,
    their paths collision-checked as ever."""
    from wsort.motion import constants as K

    cell = load_cell()
    low, high = MotionPlanner(cell), MotionPlanner(cell, PlannerOptions(carry_clear_height=K.CLEAR_HEIGHT))
    assert low.options.carry_clear_height < low.options.clear_height == high.options.carry_clear_height
    for p in "ABCDE":
        x, y = cell.points[p]
        picks = [pl.plan_pick(pl.capture_configuration(), x, y, 0.0) for pl in (low, high)]
        assert np.array_equal(picks[0].trajectory.q, picks[1].trajectory.q)
        for pad in ("red", "green", "blue"):
            place_low, place_high = (pl.plan_place(picks[0].trajectory.end, pad) for pl in (low, high))
            assert place_low.duration_s <= place_high.duration_s + 1e-3  # (TOPP-RA's own slack on another path)
            if pad == "green":
                assert place_high.duration_s - place_low.duration_s > 0.08


def test_a_transfer_bounds_its_shaped_path_from_below(planner: MotionPlanner) -> None:
    """The search sets a candidate aside by its unraised transfer's duration (:meth:`_transfer`) while that cannot
    beat the best shaped path: it must never exceed the path shaped from it, raised through a via or not."""
    from wsort.motion.shaped_search import Route

    q_grasp, _place = _place_from(planner, "C")
    slots = [(x, y) for x in (-0.02, 0.0, 0.02) for y in (-0.02, 0.02)]
    cands = [c for dx, dy in slots
             for c in planner._candidates(q_grasp, planner.places["red"].center[0] + dx,
                                          planner.places["red"].center[1] + dy, planner.z_release, None, "slot",
                                          planner._free_wrists(q_grasp))[:3]]
    raised = 0
    for cand, (h_start, h_end, z, at) in itertools.product(cands, [(0.003, 0.003, 0.05, 0.5), (0.012, 0.02, 0.12, 0.3),
                                                                    (0.003, 0.05, 0.2, 0.7)]):
        route = Route(h_start, h_end, z, at)
        starts: dict = {}
        transfer = planner._transfer(q_grasp, cand, route, starts)
        path = planner._shape(q_grasp, cand, route, starts, transfer)
        assert transfer.duration <= path.duration + 1e-9
        raised += len(path.segments) == 2
        np.testing.assert_array_equal(path(np.linspace(0, path.duration, 50)),
                                      planner._shape(q_grasp, cand, route, {})(np.linspace(0, path.duration, 50)))
    assert raised >= 5  # the raised case was exercised
