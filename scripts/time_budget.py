"""Where a run's time over the best lower bound goes (issue 17's diagnosis), in physics.

Per run, task time - ``lower_bound_best_s`` is split into:

- **stops**: ``lower_bound_s - lower_bound_best_s``, the stops the plan chose (grasp branch, pad place, release
  yaw, view) against the best ones, which ignore collisions;
- **vertical parts**: the design time of the straight vertical parts of every executed move's shaped path
  (onto a cube, off the table, onto a pad, off a released cube), during which the waist waits;
- **transfer**: the rest of the moves' time over their own bang-bang bounds;
- **other**: what remains (settling, captures on the way; near zero).

The vertical parts are an attribution, not a loss: the waist waits during them, but other joints may need that
time anyway (a pick from the capture pose is about 1.004x its bound with its 12 mm descent). So the script also
prints, per kind of move (pick, place, to the capture pose), the mean duration over the mean bound.

The moves are recorded by wrapping the planner's private ``_move`` (a diagnostic, not an API). The final move
back to the capture pose after the last release is not in the task time and is left out.

Run:  .venv/bin/python scripts/time_budget.py [--random 10] [SCENARIO:SEED ...]
"""

from __future__ import annotations

import argparse
import statistics
from typing import Any

from wsort.config import load_cell
from wsort.motion import polyline_routes
from wsort.motion.shaping import ShapedPath
from wsort.sim.episode import run_sort

_moves: list[tuple[float, float, float, bool]] = []  # duration, bound, vertical design time [s], ends in a tool action
_kinds: list[str] = []  # per move of _moves: the first word of its name (pick, place, to)


def _recording(original: Any) -> Any:
    def _move(self: Any, name: str, q_start: Any, cand: Any, plan: Any, n_cands: int) -> Any:
        move = original(self, name, q_start, cand, plan, n_cands)
        path, vertical = plan.path, 0.0
        if isinstance(path, ShapedPath):
            vertical = sum(p.duration for p in (path.start, path.end) if p is not None)
        _moves.append((move.duration_s, move.lower_bound_s, vertical, False))
        _kinds.append(name.split()[0])
        return move
    return _move


def _finishing(original: Any) -> Any:
    def _finish(self: Any, move: Any, t0: float, action: Any) -> Any:
        if _moves and action is not None:
            d, lb, v, _ = _moves[-1]
            _moves[-1] = (d, lb, v, True)
        return original(self, move, t0, action)
    return _finish


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", help="SCENARIO:SEED (default: ABC, BCD and the random seeds)")
    ap.add_argument("--random", type=int, default=10, metavar="N", help="random seeds 0..N-1 (default 10)")
    a = ap.parse_args()
    runs = ([(r.split(":")[0], int(r.split(":")[1]) if ":" in r else 0) for r in a.runs] if a.runs
            else [("ABC", 0), ("BCD", 0)] + [("random", s) for s in range(a.random)])
    polyline_routes.PolylineRoutes._move = _recording(polyline_routes.PolylineRoutes._move)  # type: ignore[method-assign]
    from wsort.motion.planner import MotionPlanner
    MotionPlanner._finish = _finishing(MotionPlanner._finish)  # type: ignore[method-assign]
    cell = load_cell()
    shares: dict[str, list[float]] = {k: [] for k in ("excess", "stops", "vertical", "transfer", "other")}
    by_kind: dict[str, list[tuple[float, float]]] = {}  # kind -> (duration, bound) of every move [s]
    print("run        task   best    own | excess = stops + vertical parts + transfer + other  [s]")
    for scenario, seed in runs:
        _moves.clear()
        _kinds.clear()
        r = run_sort(cell, scenario, seed=seed)
        for kind, (d, lb, _v, _t) in zip(_kinds, _moves, strict=True):
            by_kind.setdefault(kind, []).append((d, lb))
        moves = list(_moves)
        while moves and not moves[-1][3]:  # back to the capture pose after the last release
            moves.pop()
        task, best, own = r.task_time_s, r.lower_bound_best_s, r.lower_bound_s
        vertical = sum(v for _d, _lb, v, _t in moves)
        over = sum(d - lb for d, lb, _v, _t in moves)
        parts = {"excess": task - best, "stops": own - best, "vertical": vertical, "transfer": over - vertical}
        parts["other"] = parts["excess"] - parts["stops"] - over
        print(f"{scenario:7s}{seed:3d} {task:6.2f} {best:6.2f} {own:6.2f} | {parts['excess']:5.2f} = {parts['stops']:5.2f}"
              f" + {parts['vertical']:5.2f} + {parts['transfer']:5.2f} + {parts['other']:5.2f}"
              f"{'' if r.success else '  (not all sorted)'}")
        for k, v in parts.items():
            shares[k].append(v / best)
    print("mean share of the best bound: " + ", ".join(f"{k} {statistics.mean(v):.3f}" for k, v in shares.items()))
    for kind, dl in by_kind.items():
        d, lb = statistics.mean(x[0] for x in dl), statistics.mean(x[1] for x in dl)
        print(f"{kind:6s} {len(dl):3d} moves: duration {d:.3f} s over bound {lb:.3f} s ({d / lb:.3f}x, {d - lb:.3f} s over)")


if __name__ == "__main__":
    main()
