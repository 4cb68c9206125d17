"""Issue 15 (objects): the pile on the iiwa (20 seeds, 8 balls) and the shapes scene (10 seeds), physics-scored.

    .venv/bin/python scripts/objects_eval.py pile 0 20 out/pile      # wsort sort --scenario pile --robot iiwa14
    .venv/bin/python scripts/objects_eval.py shapes 0 10 out/shapes  # red cubes -> bin A, red balls -> bin B
    .venv/bin/python scripts/objects_eval.py pile 0 5 out/wx wx250s   # the wx250s's pile of 2 cm cubes, to its pads

Each run writes <out>/<seed>.yaml (results.yaml); a summary line per seed and totals go to stdout.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from wsort.config import load_cell
from wsort.sim.episode import run_sort

RULES = {"pile": "data/rules/pile.yaml", "shapes": "data/rules/shapes.yaml"}
VISION = {"pile": "calib/vision-pile.yaml", "shapes": "calib/vision.yaml"}
# the wx250s's pile: its 2 cm cubes on the table, each colour to its pad (no rules)
WX_PILE = ("wx250s", "pile")


def main() -> None:
    scenario, lo, hi, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
    robot = sys.argv[5] if len(sys.argv) > 5 else "iiwa14"
    out.mkdir(parents=True, exist_ok=True)
    cell = load_cell(robot=robot)
    ok = 0
    for seed in range(lo, hi):
        t0 = time.time()
        try:
            if (robot, scenario) == WX_PILE:
                r = run_sort(cell, scenario, seed=seed)
            else:
                r = run_sort(cell, scenario, seed=seed, rules=RULES[scenario], vision_path=VISION[scenario])
        except Exception as exc:  # noqa: BLE001 - a crash is a failed seed, reported
            print(f"seed {seed}: ERROR {type(exc).__name__}: {exc}", flush=True)
            continue
        r.write(out / f"{seed}.yaml")
        in_place = sum(c.sorted for c in r.cubes)
        good = r.success and not r.knocked_out and in_place == len(r.cubes)
        ok += good
        order = ", ".join(f"{p['color']} {p['shape']} r={p['apparent_size_px']:.1f}px "
                          f"h={p['height_m'] if p['height_m'] is None else round(1000 * p['height_m'])}mm"
                          for p in r.pick_order)
        print(f"seed {seed}: {'OK' if good else 'FAIL'} {in_place}/{len(r.cubes)} in place, stacked at start "
              f"{r.stacked_at_start}, knocked out {len(r.knocked_out)}, picks {r.picks}, skipped {len(r.skipped)}, "
              f"contacts {len(r.collisions)}, task {r.task_time_s:.1f} s, wall {time.time() - t0:.0f} s; "
              f"order: {order}", flush=True)
    print(f"TOTAL {scenario} {robot}: {ok}/{hi - lo} seeds with every object in its place and none knocked out",
          flush=True)


if __name__ == "__main__":
    main()
