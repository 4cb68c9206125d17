"""The best lower bound of a task: its pieces against brute force, and its place among the other figures."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from wsort.config import Cell
from wsort.motion.best_bound import Target, _bb, _Stops, best_bound, release_candidates
from wsort.motion.limits import lower_bound
from wsort.motion.planner import MotionPlanner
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


def _brute(planner: MotionPlanner, q0: np.ndarray, targets: list[Target]) -> float:
    """Every order x every grasp of every target, each move's bound from the same pieces, summed explicitly."""
    stops = _Stops(planner)
    G = [planner.grasp_goals(q0, t.x, t.y, None, t.yaw) for t in targets]
    R = {t.pad: release_candidates(planner, t.pad, q0) for t in targets}
    best = math.inf
    for order in itertools.permutations(range(len(targets))):
        pairs = [stops.via_release(G[i], R[targets[i].pad], G[j]) for i, j in itertools.pairwise(order)]
        last = stops.last_release(G[order[-1]], R[targets[order[-1]].pad])
        for choice in itertools.product(*(range(len(G[i])) for i in order)):
            cost = lower_bound(q0, G[order[0]][choice[0]], planner.vmax, planner.amax)
            for k in range(len(order) - 1):
                cost += pairs[k][choice[k], choice[k + 1]]
            best = min(best, cost + last[choice[-1]])
    return best + 2 * len(targets) * planner.cell.tool.actuation_time


@pytest.mark.parametrize("seed", range(20))
def test_the_best_bound_is_the_brute_force_minimum(cell: Cell, planner: MotionPlanner, seed: int) -> None:
    from wsort.config import get_scenario

    scn = get_scenario(cell, "random")
    cubes = 2 if seed % 2 else 3
    targets = [Target(p.x, p.y, p.yaw, p.color) for p in placements(cell, scn, seed, cubes)]
    q0 = planner.capture_configuration()
    got = best_bound(planner, q0, targets)
    assert got.exact
    assert got.seconds == pytest.approx(_brute(planner, q0, targets), abs=1e-9)


def test_the_best_bound_is_below_the_bound_of_the_stops_a_run_chose(run_cli, tmp_path) -> None:
    import yaml

    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "BCD", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert 0 < doc["lower_bound_best_s"] <= doc["lower_bound_s"] + 1e-9
    assert doc["ratio_best"] == pytest.approx(doc["task_time_s"] / doc["lower_bound_best_s"], rel=1e-3)
    assert "x the best bound" in r.out


@pytest.mark.parametrize("scenario,seed", [("ABC", 0), ("BCD", 0), ("random", 3), ("random", 8)])
def test_a_finer_release_grid_finds_no_lower_bound(cell: Cell, planner: MotionPlanner, scenario: str, seed: int,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """The releases are a grid on the pad: the bound is the least over its places, not over the whole pad. A
    grid of 13 x 13 places (the default's 5 x 5 among them) must not find a lower one: the best releases lie
    at the pad's edges and corners, which the default grid holds."""
    from wsort.config import get_scenario
    from wsort.motion import best_bound as module

    targets = [Target(p.x, p.y, p.yaw, p.color) for p in placements(cell, get_scenario(cell, scenario), seed)]
    q0 = planner.capture_configuration()
    coarse = best_bound(planner, q0, targets).seconds
    monkeypatch.setattr(module, "RELEASE_GRID", 13)
    fine = best_bound(planner, q0, targets).seconds
    assert fine <= coarse + 1e-9  # the finer grid holds every place of the coarse one
    assert fine >= coarse - 1e-4
