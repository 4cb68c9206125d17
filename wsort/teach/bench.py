"""Teach, then sort, on many seeds and robots: issue 15's evaluation of the learning half.

    python -m wsort.teach.bench --robots wx250s,iiwa14 --seeds 0-19 --out teach-bench.yaml [--jobs 2]

Per (robot, seed): ``wsort teach --scenario teach`` (the learned drops scored against the demonstrator's true
releases: within 1 cm; the learned boxes inside the containers used), then ``wsort sort --scenario teach
--rules`` on that scene's sorting layout (one cube of every taught colour at random in the recognition area,
and a yellow one, never taught): every taught cube must rest in its taught container (physics), the yellow one
must be skipped and reported. The YAML is rewritten atomically after every run, with the totals.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any


def one(robot: str, seed: int, scenario: str = "teach") -> dict[str, Any]:
    """Teach and sort once; the trial's record (plain data)."""
    from wsort.config import get_scenario, load_cell
    from wsort.sim.episode import run_sort
    from wsort.teach.session import run_teach

    t0 = time.perf_counter()
    cell = load_cell(robot=robot)
    taught = run_teach(cell, scenario, seed=seed)
    rec: dict[str, Any] = {
        "robot": robot, "seed": seed, "teach_success": taught.success, "frames": taught.frames, "fps": taught.fps,
        "drops": [{"color": d.color, "shape": d.shape, "error_mm": None if math.isnan(d.error_mm) else round(d.error_mm, 3),
                   "in_container": d.in_container} for d in taught.drops],
    }
    errs = [d.error_mm for d in taught.drops]
    rec["max_drop_error_mm"] = round(max(errs), 3) if errs and not any(math.isnan(e) for e in errs) else None
    res = run_sort(cell, scenario, seed=seed, rules=taught.rules, rules_path=f"learned (teach seed {seed})",
                   command_timeout_s=None)
    taught_colors = {r.color for r in taught.rules.rules}
    shown = set(get_scenario(cell, scenario).colors)  # every colour the demonstrator showed must be sorted
    rec.update({
        "sort_success": res.success and all(c.sorted for c in res.cubes if c.color in shown),
        "cubes": [{"color": c.color, "final": [round(v, 4) for v in c.final[:2]], "box": c.pad, "sorted": c.sorted}
                  for c in res.cubes],
        "unknown": list(res.unknown),
        "unknown_untouched": all(c.color in taught_colors or (
            abs(c.final[0] - c.start[0]) < 0.003 and abs(c.final[1] - c.start[1]) < 0.003) for c in res.cubes),
        "collisions": list(res.collisions),
        "wall_s": round(time.perf_counter() - t0, 1),
    })
    return rec


def _seeds(text: str) -> list[int]:
    out: list[int] = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b) + 1)) if b else [int(a)]
    return out


def summary(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Totals per robot: taught runs, worst drop error [mm], sorted runs, unknown colour reported."""
    out: dict[str, Any] = {}
    for robot in dict.fromkeys(r["robot"] for r in records):
        mine = [r for r in records if r["robot"] == robot]
        errs = [d["error_mm"] for r in mine for d in r["drops"] if d["error_mm"] is not None]
        out[robot] = {
            "runs": len(mine),
            "taught_within_1cm": sum(r["teach_success"] for r in mine),
            "drop_error_mm": {"mean": round(sum(errs) / len(errs), 3) if errs else None,
                              "max": round(max(errs), 3) if errs else None, "drops": len(errs)},
            "sorted_all_in_taught_container": sum(r["sort_success"] for r in mine),
            "yellow_skipped_and_reported": sum(bool(r["unknown"]) and r["unknown_untouched"] for r in mine),
            "runs_with_collisions": sum(bool(r["collisions"]) for r in mine),
        }
    return out


def main(argv: list[str] | None = None) -> int:
    from wsort.config import write_yaml

    ap = argparse.ArgumentParser(prog="python -m wsort.teach.bench", description=__doc__.split("\n")[0])
    ap.add_argument("--robots", default="wx250s,iiwa14")
    ap.add_argument("--seeds", default="0-19", help="e.g. 0-19 or 1,5,7")
    ap.add_argument("--scenario", default="teach")
    ap.add_argument("--out", type=Path, default=Path("teach-bench.yaml"))
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args(argv)
    trials = [(r, s) for r in a.robots.split(",") for s in _seeds(a.seeds)]
    records: list[dict[str, Any]] = []
    cmd = "python -m wsort.teach.bench " + " ".join(argv if argv is not None else sys.argv[1:])

    def write() -> None:
        write_yaml(a.out, {"version": 1, "command": cmd, "summary": summary(records), "trials": records},
                   header="wsort teach bench: teach then sort --rules, per robot and seed (physics-scored)")

    with ProcessPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = [pool.submit(one, r, s, a.scenario) for r, s in trials]
        for f in futures:
            rec = f.result()
            records.append(rec)
            write()
            print(f"{rec['robot']} seed {rec['seed']}: taught {rec['teach_success']} (max error "
                  f"{rec['max_drop_error_mm']} mm), sorted {rec['sort_success']}, unknown {rec['unknown']}", flush=True)
    write()
    s = summary(records)
    print(s)
    ok = all(v["taught_within_1cm"] == v["runs"] == v["sorted_all_in_taught_container"] for v in s.values())
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
