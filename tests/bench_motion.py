"""Motion benchmark (reported, not a timed test): planning time and duration / lower bound per move.

Run:  .venv/bin/python tests/bench_motion.py [--repeat 5] [--vmax 1.5] [--amax 3.0]

Five cubes stand at the named points A-E (yaws below); each is picked from the capture pose and placed on
the red pad, with the other cubes still on the table and the cubes already placed on the pad as inflated
obstacles, then the arm returns to the capture pose. The same sequence is planned by wsort (blended) and
by the stop-at-every-waypoint baseline (each segment rest to rest).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

from wsort.config import load_cell
from wsort.motion.collision import Obstacle, cube_obstacle
from wsort.motion.constants import PLACED_CUBE_MARGIN
from wsort.motion.planner import MotionPlanner, PlannerOptions

YAWS_DEG = {"A": 37.0, "B": 0.0, "C": -20.0, "D": 45.0, "E": 10.0}


def run(planner: MotionPlanner) -> tuple[list[tuple[str, str, float, float, float, str]], list[float]]:
    cell = planner.cell
    q_cap = planner.capture_configuration()
    on_table = {p: (*cell.points[p], math.radians(YAWS_DEG[p])) for p in "ABCDE"}
    placed: list[Obstacle] = []
    rows, pp_times = [], []
    q = q_cap
    for p in "ABCDE":
        x, y, yaw = on_table.pop(p)
        obs = planner.obstacles([(f"cube {k}", *v) for k, v in on_table.items()], placed)
        t0 = time.perf_counter()
        pick = planner.plan_pick(q, x, y, yaw, obs)
        place = planner.plan_place(pick.trajectory.end, "red", obs)
        pp_times.append(time.perf_counter() - t0)
        released = (place.tool_target[0], place.tool_target[1], place.tool_target[3])
        obs = planner.obstacles([(f"cube {k}", *v) for k, v in on_table.items()], placed)
        back = planner.plan_to(place.trajectory.end, q_cap, obs, name="to capture", released=released)
        placed.append(cube_obstacle(f"placed {p}", *released, cell.cube.edge, PLACED_CUBE_MARGIN, cell.pad_thickness))
        for label, m in (("pick", pick), ("place", place), ("return", back)):
            rows.append((p, label, m.duration_s, m.lower_bound_s, m.ratio, f"{m.route} ({m.timing})"))
        q = back.trajectory.end
    return rows, pp_times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--vmax", type=float, default=None)
    ap.add_argument("--amax", type=float, default=None)
    ap.add_argument("--candidates", type=int, default=None, help="grasp/place candidates fully timed (default 2)")
    args = ap.parse_args()
    cell = load_cell().with_limits(args.vmax, args.amax)
    opts = PlannerOptions() if args.candidates is None else PlannerOptions(candidates_timed=args.candidates)
    fast, base = MotionPlanner(cell, opts), MotionPlanner(cell, PlannerOptions(stop_at_waypoints=True))
    run(fast)  # warm-up (URDF parsing, caches)
    times: list[float] = []
    for _ in range(args.repeat):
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
          f"{2 * 5 * cell.gripper.actuation_time:.2f} s more in both)")


if __name__ == "__main__":
    main()
