"""Issue 19's check, through the command line: export a run as ROS 2 messages, replay it in physics, compare.

Per run (ABC, BCD, E and random seeds 0..N-1, or those given):

1. ``wsort sort --scenario S --seed N --out D/results.yaml --log D/joints.csv --trajectory-out D/run.yaml
   --bag D/run_bag``, the planned trajectories the arm tracked;
2. ``wsort replay D/run.yaml --out D/replay.yaml`` and ``wsort replay D/run_bag --out D/replay_bag.yaml``;
3. ``wsort export D --out D/csv.yaml`` (the joint log's measured positions), then ``wsort replay D/csv.yaml``.

Each replay's worst cube displacement from where the run left it [mm], its task time minus the run's in
physics steps, and whether every cube ended on its pad, as one table. Exit code 1 when any replay
failed to sort a cube or a command failed.

Run:  .venv/bin/python scripts/replay_eval.py [--random 10] [--planner stop-and-go] [--dir DIR] [SCENARIO:SEED ...]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

STEP_S = 1.0 / 240.0  # the simulation's physics step [s]


def _wsort(*args: str) -> None:
    cmd = [sys.executable, "-m", "wsort", *args]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode not in (0, 1):  # 1: a cube left unsorted, reported in the table
        raise RuntimeError(f"{' '.join(cmd[2:])}: exit {done.returncode}: {done.stderr.strip()[-400:]}")


def _row(label: str, replay_yaml: Path) -> tuple[str, float, int, bool]:
    r = yaml.safe_load(replay_yaml.read_text())
    steps = round(r["task_time_difference_s"] / STEP_S)
    return label, float(r["worst_displacement_mm"]), steps, bool(r["success"])


def evaluate(runs: list[tuple[str, int]], root: Path, planner: str = "wsort") -> list[tuple[str, str, float, int, bool]]:
    rows = []
    for scenario, seed in runs:
        d = root / f"{scenario}-{seed}"
        d.mkdir(parents=True, exist_ok=True)
        _wsort("sort", "--scenario", scenario, "--seed", str(seed), "--planner", planner, "--out", str(d / "results.yaml"),
               "--log", str(d / "joints.csv"), "--trajectory-out", str(d / "run.yaml"), "--bag", str(d / "run_bag"))
        _wsort("replay", str(d / "run.yaml"), "--out", str(d / "replay.yaml"))
        _wsort("replay", str(d / "run_bag"), "--out", str(d / "replay_bag.yaml"))
        _wsort("export", str(d), "--out", str(d / "csv.yaml"))
        _wsort("replay", str(d / "csv.yaml"), "--out", str(d / "replay_csv.yaml"))
        for form, f in (("trajectory-out yaml", "replay.yaml"), ("trajectory-out bag", "replay_bag.yaml"),
                        ("joints.csv export", "replay_csv.yaml")):
            label, mm, steps, ok = _row(form, d / f)
            rows.append((f"{scenario} {seed}", label, mm, steps, ok))
            print(f"{scenario:7s} {seed:3d} {label:20s} worst {mm:8.4f} mm  {steps:+4d} steps  "
                  f"{'sorted' if ok else 'NOT SORTED'}", flush=True)
    return rows


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", help="SCENARIO:SEED (default: ABC, BCD, E and the random seeds)")
    ap.add_argument("--random", type=int, default=10, metavar="N", help="random seeds 0..N-1 (default 10)")
    ap.add_argument("--planner", default="wsort", help="the planner of the runs (e.g. stop-and-go)")
    ap.add_argument("--dir", type=Path, default=None, help="keep every file here (default: a temporary folder)")
    a = ap.parse_args()
    runs = ([(r.split(":")[0], int(r.split(":")[1]) if ":" in r else 0) for r in a.runs] if a.runs
            else [("ABC", 0), ("BCD", 0), ("E", 0)] + [("random", s) for s in range(a.random)])
    try:
        if a.dir is not None:
            rows = evaluate(runs, a.dir, a.planner)
        else:
            with tempfile.TemporaryDirectory() as tmp:
                rows = evaluate(runs, Path(tmp), a.planner)
    except RuntimeError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    for form in ("trajectory-out yaml", "trajectory-out bag", "joints.csv export"):
        sel = [r for r in rows if r[1] == form]
        steps = [r[3] for r in sel]
        print(f"{form:20s} {len(sel)} runs: worst displacement {max(r[2] for r in sel):.4f} mm, "
              f"task time {min(steps):+d} to {max(steps):+d} steps, {sum(r[4] for r in sel)}/{len(sel)} sorted")
    return 0 if all(r[4] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
