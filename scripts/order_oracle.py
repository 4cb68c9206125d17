"""How far wsort's pick order is from the fastest order in physics (issue 17's "ranked by the bound, then timed").

Per scene, the sort runs once with wsort's own order (the order of the best lower bound) and once with every
order of its cubes forced, in physics. It prints each scene's task times, and over the scenes: own / fastest
order, and the ratio to the best bound with wsort's order and with the fastest order (an oracle that no
planner has: the most that choosing the order better could give).

An order is forced by wrapping the sorting loop's ``best_order`` (a diagnostic, not an API): the first call's
detections are numbered by their table position (sorted by x, then y), and every call ranks the detections
by the number of the nearest first detection in the forced order.

Run:  .venv/bin/python scripts/order_oracle.py [--random 20] [--jobs 2] [--out oracle.json]
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
from multiprocessing import Pool
from typing import Any

Job = tuple[str, int, tuple[int, ...] | None]  # scenario, seed, forced order (None: wsort's own)


def run(job: Job) -> tuple[str, int, list[int] | None, bool, float, float]:
    """One sort in physics: scenario, seed, forced order, success, task time and best bound [s]."""
    import wsort.sort.controller as controller
    from wsort.config import load_cell
    from wsort.sim.episode import run_sort
    from wsort.sort.ordering import best_order
    from wsort.sort.outcome import xy_of

    scenario, seed, order = job
    first: list[tuple[float, float]] = []

    def forced(planner: Any, bounds: Any, placing: Any, q: Any, dets: list[Any]) -> list[Any]:
        if order is None:
            return best_order(planner, bounds, placing, q, dets)
        if not first:
            first.extend(sorted(xy_of(d) for d in dets))

        def rank(d: Any) -> int:
            x, y = xy_of(d)
            k = min(range(len(first)), key=lambda i: (first[i][0] - x) ** 2 + (first[i][1] - y) ** 2)
            return order.index(k) if k in order else len(order)
        return sorted(dets, key=rank)

    controller.best_order = forced  # type: ignore[assignment]
    r = run_sort(load_cell(), scenario, seed=seed)
    return scenario, seed, None if order is None else list(order), r.success, r.task_time_s, r.lower_bound_best_s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--random", type=int, default=20, metavar="N", help="random seeds 0..N-1 (default 20)")
    ap.add_argument("--cubes", type=int, default=3, help="cubes per scene (every order of them is run)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None, help="also write every run to this JSON file")
    a = ap.parse_args()
    scenes = [("ABC", 0), ("BCD", 0)] + [("random", s) for s in range(a.random)]
    jobs: list[Job] = [(sc, sd, o) for sc, sd in scenes
                       for o in [None, *itertools.permutations(range(a.cubes))]]
    with Pool(a.jobs) as pool:
        runs = pool.map(run, jobs, chunksize=1)
    if a.out:
        with open(a.out, "w") as f:
            json.dump(runs, f)
    own_over_best, ratio_own, ratio_best = [], [], []
    for sc, sd in scenes:
        mine = [r for r in runs if r[:2] == (sc, sd)]
        own = next(r for r in mine if r[2] is None)
        forced = [r for r in mine if r[2] is not None and r[3]]
        fastest = min(forced, key=lambda r: r[4])
        own_over_best.append(own[4] / fastest[4])
        if sc == "random":
            ratio_own.append(own[4] / own[5])
            ratio_best.append(fastest[4] / own[5])
        print(f"{sc:6s}{sd:3d}  own {own[4]:6.2f} s{'' if own[3] else ' (not all sorted)'}  fastest {fastest[4]:6.2f} s "
              f"{fastest[2]}  best bound {own[5]:5.2f} s  orders: "
              + " ".join(f"{r[4]:.2f}" for r in sorted(forced, key=lambda r: r[2] or [])))
    print(f"own / fastest order: median {statistics.median(own_over_best):.3f}, mean {statistics.mean(own_over_best):.3f}, "
          f"worst {max(own_over_best):.3f}")
    print(f"random scenes, ratio to the best bound (median): own order {statistics.median(ratio_own):.3f}, "
          f"fastest order {statistics.median(ratio_best):.3f}")


if __name__ == "__main__":
    main()
