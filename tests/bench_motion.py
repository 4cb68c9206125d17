"""Motion benchmark (reported, not a timed test): planning time and duration / lower bound per move.

Run:  .venv/bin/python tests/bench_motion.py [--repeat 5] [--vmax 1.5] [--amax 3.0] [--random 20]

Five cubes stand at the named points A-E (yaws below); each is picked from the capture pose and placed on
the red pad, with the other cubes still on the table and the cubes already placed on the pad as inflated
obstacles, then the arm returns to the capture pose. The same sequence is planned by wsort (blended) and
by the stop-at-every-waypoint baseline (each segment rest to rest).

``--random N`` also plans the random scenario's scenes for seeds 0..N-1 (each cube picked in turn, placed on
the pad of its colour, then back to the capture pose), for the spread of planning times over varied scenes.
``--phases`` then plans A-E (and the random scenes) once more with the planner's main steps timed: per pick
and per place, the milliseconds and calls of each (inclusive: a leaning variant's shape and check are also in
``_leaning``), to see where the time goes. The timed figures above it are measured without that wrapping.
The host's speed drifts: the time of a 10^7-step Python loop is printed with the figures.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import functools
import math
import statistics
import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from wsort.config import load_cell, load_scenarios
from wsort.errors import PlanningError, UnreachableError
from wsort.motion import goals, shaped_search
from wsort.motion.collision import CollisionScene, Obstacle, cube_obstacle
from wsort.motion.constants import PLACED_CUBE_MARGIN
from wsort.motion.planner import MotionPlanner, Move, PlannerOptions
from wsort.sim.scenarios import placements

YAWS_DEG = {"A": 37.0, "B": 0.0, "C": -20.0, "D": 45.0, "E": 10.0}


Cube = tuple[str, float, float, float, str]  # name, x [m], y [m], yaw [rad], pad colour
Moves = tuple[Move, Move, Move]  # pick, place, return to the capture pose


def plan_sequence(planner: MotionPlanner, cubes: list[Cube], tolerate: bool = False
                  ) -> list[tuple[str, Moves | None, float]]:
    """Each cube in turn: picked from where the arm is, placed on its pad, then back to the capture pose, with
    the other cubes on the table and those already placed as obstacles. Per cube: its name, its moves, and
    the planning time of the pick and the place [s]. With ``tolerate``, a cube that cannot be planned is left
    on the table (moves ``None``), as the sort stage would skip it."""
    cell = planner.cell
    q_cap = planner.capture_configuration()
    on_table = {name: (x, y, yaw) for name, x, y, yaw, _pad in cubes}
    placed: list[Obstacle] = []
    out: list[tuple[str, Moves | None, float]] = []
    q = q_cap
    for name, x, y, yaw, pad in cubes:
        on_table.pop(name)
        obs = planner.obstacles([(f"cube {k}", *v) for k, v in on_table.items()], placed)
        t0 = time.perf_counter()
        try:
            pick = planner.plan_pick(q, x, y, yaw, obs)
            place = planner.plan_place(pick.trajectory.end, pad, obs)
        except (PlanningError, UnreachableError):
            if not tolerate:
                raise
            out.append((name, None, math.nan))
            continue
        t = time.perf_counter() - t0
        released = (place.tool_target[0], place.tool_target[1], place.tool_target[3])
        back = planner.plan_to(place.trajectory.end, q_cap, obs, name="to capture", released=released)
        placed.append(cube_obstacle(f"placed {name}", *released, cell.cube.edge, PLACED_CUBE_MARGIN,
                                    cell.pad_thickness))
        out.append((name, (pick, place, back), t))
        q = back.trajectory.end
    return out


def run(planner: MotionPlanner) -> tuple[list[tuple[str, str, float, float, float, str]], list[float]]:
    """The A-E sequence onto the red pad: a row per move, and the planning time per pick-and-place [s]."""
    cubes = [(p, *planner.cell.points[p], math.radians(YAWS_DEG[p]), "red") for p in "ABCDE"]
    rows, pp_times = [], []
    for p, moves, t in plan_sequence(planner, cubes):
        assert moves is not None
        pp_times.append(t)
        for label, m in zip(("pick", "place", "return"), moves, strict=True):
            rows.append((p, label, m.duration_s, m.lower_bound_s, m.ratio, f"{m.route} ({m.timing})"))
    return rows, pp_times


def run_random(planner: MotionPlanner, seeds: range) -> tuple[list[float], int]:
    """Planning times [s] of every pick-and-place of the random scenes of ``seeds``, and how many cubes
    could not be planned (skipped, as the sort stage would)."""
    scenario = load_scenarios(planner.cell)["random"]
    times, skipped = [], 0
    for seed in seeds:
        cubes = [(str(i), c.x, c.y, c.yaw, c.color)
                 for i, c in enumerate(placements(planner.cell, scenario, seed))]
        for _name, moves, t in plan_sequence(planner, cubes, tolerate=True):
            if moves is None:
                skipped += 1
            else:
                times.append(t)
    return times, skipped


# the steps timed by --phases: (class, method), each inside a pick or a place
PHASES: list[tuple[type, str]] = [
    (goals.GoalSearch, "_grasp_candidates"), (MotionPlanner, "_slot_candidates"), (CollisionScene, "__init__"),
    (CollisionScene, "check_path"), (shaped_search.ShapedSearch, "_shape"), (shaped_search.ShapedSearch, "_transfer"), (shaped_search.ShapedSearch, "_leaning"),
    (shaped_search.ShapedSearch, "_timed"), (goals.GoalSearch, "_ik"), (goals.GoalSearch, "_branch_solutions"),
]


@contextlib.contextmanager
def phases_timed() -> Iterator[tuple[dict[tuple[str, str], float], collections.Counter[tuple[str, str]]]]:
    """Wrap ``plan_pick``, ``plan_place`` and the :data:`PHASES` with timers while the block runs: seconds and
    calls per (move, step), the move's own total under "total". The methods are restored on exit."""
    seconds: dict[tuple[str, str], float] = collections.defaultdict(float)
    calls: collections.Counter[tuple[str, str]] = collections.Counter()
    inside: list[str] = []
    saved = [(cls, name, cls.__dict__[name]) for cls, name in [*PHASES, (MotionPlanner, "plan_pick"),
                                                                (MotionPlanner, "plan_place")]]

    def timed(f: Callable[..., Any], step: str, move: str | None) -> Callable[..., Any]:
        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            if move is None and not inside:
                return f(*args, **kwargs)
            if move is not None:
                inside.append(move)
            key = (inside[-1], step)
            t0 = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                seconds[key] += time.perf_counter() - t0
                calls[key] += 1
                if move is not None:
                    inside.pop()
        return wrapper

    for cls, name, f in saved:
        move = {"plan_pick": "pick", "plan_place": "place"}.get(name) if cls is MotionPlanner else None
        setattr(cls, name, timed(f, "total" if move else "scene" if name == "__init__" else name, move))
    try:
        yield seconds, calls
    finally:
        for cls, name, f in saved:
            setattr(cls, name, f)


def print_phases(title: str, seconds: dict[tuple[str, str], float], calls: collections.Counter[tuple[str, str]]
                 ) -> None:
    """The --phases table: per pick-and-place, each step's milliseconds and calls."""
    n = max(calls[("pick", "total")], 1)
    print(f"{title}: where the time goes, per pick-and-place ({n} planned; inclusive times)")
    for move in ("pick", "place"):
        for (m, step), sec in sorted(seconds.items(), key=lambda kv: -kv[1]):
            if m == move:
                print(f"  {move:5} {step:20} {sec / n * 1e3:6.2f} ms  {calls[(m, step)] / n:5.1f} calls")


def reference_loop_s() -> float:
    """Seconds for a 10^7-step Python loop: how fast the host runs right now."""
    t0 = time.perf_counter()
    total = 0
    for i in range(10**7):
        total += i
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--vmax", type=float, default=None)
    ap.add_argument("--amax", type=float, default=None)
    ap.add_argument("--candidates", type=int, default=None, help="grasp/place candidates fully timed (default 2)")
    ap.add_argument("--random", type=int, default=0, metavar="N", help="also plan the random scenes of seeds 0..N-1")
    ap.add_argument("--phases", action="store_true", help="then the time of the planner's main steps, per move")
    args = ap.parse_args()
    ref_before = reference_loop_s()
    cell = load_cell().with_limits(args.vmax, args.amax)
    opts = PlannerOptions() if args.candidates is None else PlannerOptions(candidates_timed=args.candidates)
    fast, base = MotionPlanner(cell, opts), MotionPlanner(cell, PlannerOptions(stop_at_waypoints=True))
    run(fast)  # warm-up (URDF parsing, the models' caches)
    times: list[float] = []
    for _ in range(args.repeat):  # a new planner each time: no IK it remembers from the same moves planned before
        fast = MotionPlanner(cell, opts)
        rows, t = run(fast)
        times += t
    base_rows, base_t = run(base)
    print(f"limits: vmax {cell.limits.velocity[0]} rad/s, amax {cell.limits.acceleration[0]} rad/s^2, "
          f"{cell.sim_rate_hz:.0f} Hz")
    print(f"planning time per pick-and-place (IK + path + collision check + TOPP-RA), {len(times)} runs: "
          f"median {statistics.median(times) * 1e3:.1f} ms, max {max(times) * 1e3:.1f} ms "
          f"(baseline median {statistics.median(base_t) * 1e3:.1f} ms)")
    print(f"{'cube':4} {'move':7} {'LB [s]':>7} | {'wsort [s]':>9} {'ratio':>6} | {'stop-go [s]':>11} {'ratio':>6} | "
          "wsort route (timing)")
    for (p, label, d, lb, r, how), (_, _, bd, _blb, br, _) in zip(rows, base_rows, strict=True):
        print(f"{p:4} {label:7} {lb:7.3f} | {d:9.3f} {r:6.3f} | {bd:11.3f} {br:6.3f} | {how}")
    tot = sum(r[2] for r in rows)
    btot = sum(r[2] for r in base_rows)
    print(f"total arm time: wsort {tot:.2f} s, stop-and-go {btot:.2f} s (gripper: "
          f"{2 * 5 * cell.tool.actuation_time:.2f} s more in both)")
    if args.random > 0:
        rt, skipped = run_random(fast, range(args.random))
        print(f"random scenes, seeds 0-{args.random - 1}: {len(rt)} pick-and-place planned ({skipped} skipped): "
              f"median {statistics.median(rt) * 1e3:.1f} ms, p90 {np.percentile(rt, 90) * 1e3:.1f} ms, "
              f"max {max(rt) * 1e3:.1f} ms")
    if args.phases:
        with phases_timed() as (seconds, calls):
            run(MotionPlanner(cell, opts))
        print_phases("A-E", seconds, calls)
        if args.random > 0:
            with phases_timed() as (seconds, calls):
                run_random(MotionPlanner(cell, opts), range(args.random))
            print_phases(f"random scenes, seeds 0-{args.random - 1}", seconds, calls)
    print(f"host: a 10^7-step Python loop took {ref_before:.2f} s before and {reference_loop_s():.2f} s after")


if __name__ == "__main__":
    main()
