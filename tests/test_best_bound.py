"""The best lower bound of a task: its pieces against brute force, and its place among the other figures."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from wsort.config import Cell
from wsort.motion.best_bound import Target, _bb, _Stops, best_bound
from wsort.motion.limits import lower_bound_matrix
from wsort.motion.planner import MotionPlanner
from wsort.motion.release_grid import release_places
from wsort.sim.scenarios import placements

YAW_GRID = 4001  # yaw-joint values of the brute-force search over a release's yaw


@pytest.fixture(scope="module")
def planner(cell: Cell) -> MotionPlanner:
    return MotionPlanner(cell)


def test_the_release_yaw_formula_is_the_minimum_over_every_yaw(planner: MotionPlanner) -> None:
    """g -> r -> n with the release's yaw joint free: the closed form against a dense search of that joint."""
    stops = _Stops(planner)
    rng = np.random.default_rng(3)
    yj, lo, hi = stops.yj, planner.kin.lower, planner.kin.upper
    grid = np.linspace(lo[yj], hi[yj], YAW_GRID)
    for _ in range(60):
        g, r, n = (rng.uniform(lo, hi) for _ in range(3))
        got = stops.via_release(g[None, :], r[None, :], n[None, :])[0, 0]
        R = np.repeat(r[None, :], YAW_GRID, axis=0)
        R[:, yj] = grid
        A = np.max(_bb(R - g, stops.v, stops.a), axis=1)
        B = np.max(_bb(n - R, stops.v, stops.a), axis=1)
        brute = float(np.min(A + B))
        step = float(np.max(_bb(np.array([grid[1] - grid[0]] * len(lo)), stops.v, stops.a)))
        assert got <= brute + 1e-9  # never above any yaw's cost
        assert got >= brute - 2 * step - 1e-9  # and the grid's best is within its resolution of it


BRUTE_PITCH = 0.02  # [m] the release grid of the brute-force comparisons (5 x 5 places a pad: every assignment)


def _brute(planner: MotionPlanner, q0: np.ndarray, targets: list[Target], exclusive: bool = True) -> float:
    """Every order x every assignment of grid places to the targets (with ``exclusive``, those of one pad an
    edge apart or more) x every grasp and release there, the chain's moves summed explicitly (vectorised over
    the assignments)."""
    stops = _Stops(planner)
    edge = planner.cell.cube.edge
    G = [planner.grasp_goals(q0, t.x, t.y, None, t.yaw) for t in targets]
    rel = {t.pad: release_places(planner, t.pad, q0) for t in targets}
    R = [rel[t.pad] for t in targets]
    n = len(targets)

    def at(i: int, p: int) -> np.ndarray:  # target i's release configurations at place p
        return R[i].q[R[i].place == p]

    best = math.inf
    for order in itertools.permutations(range(n)):
        cost = lower_bound_matrix(q0[None, :], G[order[0]], planner.vmax, planner.amax)  # (1, M): no place yet
        for i, j in itertools.pairwise(order):  # cost: (P^k, M) over the places of the first k targets
            step = np.stack([stops.via_release(G[i], at(i, p), G[j]) for p in range(len(R[i].xy))])  # (P, M, L)
            cost = np.min(cost[:, None, :, None] + step[None, :, :, :], axis=2).reshape(-1, step.shape[2])
        i = order[-1]
        step = np.stack([stops.last_release(G[i], at(i, p)) for p in range(len(R[i].xy))])  # (P, M)
        total = np.min(cost[:, None, :] + step[None, :, :], axis=2).reshape(-1)  # (P^n,), places in order
        ok = np.ones_like(total, dtype=bool)
        if exclusive:
            idx = np.indices([len(R[k].xy) for k in order]).reshape(n, -1)  # each assignment's place of each
            for a, b in itertools.combinations(range(n), 2):
                ta, tb = order[a], order[b]
                if targets[ta].pad == targets[tb].pad:
                    d = np.linalg.norm(R[ta].xy[idx[a]] - R[tb].xy[idx[b]], axis=1)
                    ok &= d >= edge - 1e-9
        best = min(best, float(np.min(total[ok])))
    return best + 2 * n * planner.cell.tool.actuation_time


@pytest.mark.parametrize("seed", range(20))
def test_the_best_bound_is_the_brute_force_minimum(cell: Cell, planner: MotionPlanner, seed: int,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """On 20 small scenes (2 or 3 cubes; 13 with two or three of one colour), the search's bound is the least
    over every order, grasp, and assignment of release places in which a pad's cubes lie an edge apart; and
    above the relaxed bound (any places), by as much as the brute force says where a pad holds two cubes."""
    from wsort.config import get_scenario
    from wsort.motion import release_grid

    monkeypatch.setattr(release_grid, "RELEASE_PITCH", BRUTE_PITCH)
    scn = get_scenario(cell, "random")
    cubes = 2 if seed % 2 else 3
    targets = [Target(p.x, p.y, p.yaw, p.color) for p in placements(cell, scn, seed, cubes)]
    q0 = planner.capture_configuration()
    got = best_bound(planner, q0, targets)
    assert got.exact and got.settled
    assert got.seconds == pytest.approx(_brute(planner, q0, targets), abs=1e-9)
    relaxed = _brute(planner, q0, targets, exclusive=False)
    assert got.seconds >= relaxed - 1e-9
    for (i, a), (j, b) in itertools.combinations(enumerate(got.release_xy), 2):  # the stops it reports
        if targets[i].pad == targets[j].pad:
            assert math.dist(a, b) >= cell.cube.edge - 1e-9


def test_the_brute_force_scenes_hold_pads_with_two_cubes(cell: Cell) -> None:
    """The comparison above is not only of scenes whose cubes go to three pads (where places never clash)."""
    from wsort.config import get_scenario

    scn = get_scenario(cell, "random")
    colours = [[p.color for p in placements(cell, scn, seed, 2 if seed % 2 else 3)] for seed in range(20)]
    assert sum(len(set(c)) < len(c) for c in colours) >= 10


def test_the_best_bound_is_below_the_bound_of_the_stops_a_run_chose(run_cli, tmp_path) -> None:
    import yaml

    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "BCD", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert 0 < doc["lower_bound_search_s"] <= doc["lower_bound_s"] + 1e-9  # the search's own bound, not the min
    assert doc["lower_bound_best_s"] == doc["lower_bound_search_s"]
    assert doc["ratio_best"] == pytest.approx(doc["task_time_s"] / doc["lower_bound_best_s"], rel=1e-3)
    assert "x the best bound" in r.out and "own stops: the search" not in r.out


def test_the_best_bound_is_the_least_of_the_search_and_a_complete_runs_stops() -> None:
    from wsort.sim.task_bound import best_of

    assert best_of(3.3, 3.2, True) == 3.2
    assert best_of(3.1, 3.2, True) == 3.1
    assert best_of(3.3, 3.2, False) == 3.3  # a run that left a cube did a smaller task
    assert best_of(3.3, 0.0, True) == 3.3
    assert math.isnan(best_of(math.nan, 3.2, True))  # no bound of the task: none from a run either


def test_a_redundant_arms_own_stops_can_be_its_best_bound(run_cli, tmp_path) -> None:
    """The iiwa's random 13: its IK, started where the arm is, grasps the third cube between the self-motion
    samples of the search (3.301 s of its own stops against the search's 3.336 s). The headline is taken over
    the lower, and both are reported."""
    import yaml

    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "iiwa14", "--scenario", "random", "--seed", "13", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"]
    assert doc["lower_bound_s"] < doc["lower_bound_search_s"]
    assert doc["lower_bound_best_s"] == doc["lower_bound_s"]
    assert doc["ratio_best"] == pytest.approx(doc["task_time_s"] / doc["lower_bound_s"], rel=1e-3)
    assert "own stops: the search" in r.out


@pytest.mark.parametrize("scenario,seed", [("ABC", 0), ("random", 0), ("random", 7)])
def test_a_finer_release_grid_finds_no_lower_bound(cell: Cell, planner: MotionPlanner, scenario: str, seed: int,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """The releases are a grid on the pad: the bound is the least over its places, not over the whole pad. A
    grid of half the pitch (the default's places among them) must not find a lower one by more than 10^-4 s:
    on three pads (ABC), two cubes on one (random 0) and three (random 7), where the second and third cube
    of a pad must lie an edge from the first and the grid's places decide how near they may come."""
    from wsort.config import get_scenario
    from wsort.motion import release_grid

    targets = [Target(p.x, p.y, p.yaw, p.color) for p in placements(cell, get_scenario(cell, scenario), seed)]
    q0 = planner.capture_configuration()
    coarse = best_bound(planner, q0, targets)
    monkeypatch.setattr(release_grid, "RELEASE_PITCH", release_grid.RELEASE_PITCH / 2)
    fine = best_bound(planner, q0, targets)
    assert coarse.settled and fine.settled
    assert fine.seconds <= coarse.seconds + 1e-9  # the finer grid holds every place of the coarse one
    assert fine.seconds >= coarse.seconds - 1e-4


@pytest.mark.parametrize("cubes,seed", [(4, 0), (4, 1), (4, 2), (5, 1)])
def test_every_order_by_dynamic_programming_is_the_permutations_minimum(cell: Cell, planner: MotionPlanner,
                                                                         cubes: int, seed: int,
                                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """From ``HELD_KARP_FROM`` objects on, every order is evaluated by dynamic programming over the sets of
    objects done instead of one permutation at a time: the same bound, and an order that reaches it."""
    from wsort.config import get_scenario
    from wsort.motion import best_bound as module

    targets = [Target(p.x, p.y, p.yaw, p.color) for p in placements(cell, get_scenario(cell, "random"), seed, cubes)]
    q0 = planner.capture_configuration()
    monkeypatch.setattr(module, "HELD_KARP_FROM", 99)
    each = best_bound(planner, q0, targets)
    monkeypatch.setattr(module, "HELD_KARP_FROM", 1)
    sets = best_bound(planner, q0, targets)
    assert each.settled and sets.settled
    assert sets.seconds == pytest.approx(each.seconds, abs=1e-9)
    assert sorted(sets.order) == list(range(cubes))


def test_dynamic_programming_keeps_the_pushes_rules(cell: Cell, planner: MotionPlanner,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """With pushes (fixed stops, in their order, each before its object's pick, a pick last), the sets of
    items done give the permutations' bound too."""
    from wsort.motion import best_bound as module
    from wsort.motion.best_bound import PushStops

    q0 = planner.capture_configuration()
    targets = [Target(0.22, -0.03, 0.0, "red"), Target(0.25, 0.05, 0.3, "red"), Target(0.18, 0.08, 0.5, "blue")]
    pushes = []
    for k, (x, y) in enumerate(((0.20, -0.03), (0.25, 0.03))):
        g = planner.grasp_goals(q0, x, y, None, 0.0)[0]
        pushes.append(PushStops(np.array([g, g, q0]), k))
    monkeypatch.setattr(module, "HELD_KARP_FROM", 99)
    each = best_bound(planner, q0, targets, pushes=pushes)
    monkeypatch.setattr(module, "HELD_KARP_FROM", 1)
    sets = best_bound(planner, q0, targets, pushes=pushes)
    assert each.settled and sets.settled
    assert sets.seconds == pytest.approx(each.seconds, abs=1e-9)
    at = {item: pos for pos, item in enumerate(sets.order)}
    assert at[3] < at[4] and at[3] < at[0] and at[4] < at[1] and sets.order[-1] < 3


def test_a_greedy_bound_of_many_targets_makes_its_tables_on_demand(planner: MotionPlanner,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    """Beyond ``MAX_EXACT`` targets the order is greedy: it asks for about half the target-to-target tables and
    keeps only its own order's. The bound is the one made with every table made up front."""
    from wsort.config import load_scenarios
    from wsort.motion import best_bound as bb

    cell = planner.cell
    cubes = placements(cell, load_scenarios(cell)["random"], 3, bb.MAX_EXACT + 2)
    targets = [Target(c.x, c.y, c.yaw, c.color) for c in cubes]
    q0 = planner.capture_configuration()
    made: list[tuple[int, int]] = []
    kept: list[set[tuple[int, int]]] = []

    class Counted(bb._PairTables):
        def __missing__(self, key: tuple[int, int]) -> np.ndarray:
            made.append(key)
            return super().__missing__(key)

    class Eager(bb._PairTables):
        def __init__(self, stops: bb._Stops, G: list[np.ndarray], R: list[object]) -> None:
            super().__init__(stops, G, R)
            for i, j in itertools.permutations(range(len(G)), 2):
                self[(i, j)] = stops.via_each_release(G[i], R[i].q, G[j])  # type: ignore[attr-defined]
            kept.append(self)  # type: ignore[arg-type]

    monkeypatch.setattr(bb, "_PairTables", Counted)
    lazy = best_bound(planner, q0, targets)
    monkeypatch.setattr(bb, "_PairTables", Eager)
    eager = best_bound(planner, q0, targets)
    assert (lazy.seconds, lazy.order, lazy.release_xy) == (eager.seconds, eager.order, eager.release_xy)
    n = len(targets)
    assert len(set(made)) == len(made) < n * (n - 1)  # each made once, not all of them
    assert set(kept[0]) == set(itertools.pairwise(eager.order))  # only the order's own tables are kept
    with pytest.raises(KeyError):
        bb._PairTables(bb._Stops(planner), [np.zeros((1, 6))], [])[(0, 0)]
