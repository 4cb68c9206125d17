"""Blocked cubes: a cube no path reaches now is deferred behind the others, not skipped at once; when every cube
left is blocked, one is pushed apart (tests/test_push.py) or, with pushing off, each is skipped with its reason
and stays an obstacle (no contact with it)."""

from __future__ import annotations

import yaml


def test_a_blocked_cube_is_deferred_and_a_deadlock_skipped_without_contact(run_cli, tmp_path) -> None:
    # `pair`: two cubes touching side by side, no grasp fits between them
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "pair", "--max-pushes", "0", "--out", out)
    assert r.exit_code == 1, r.output  # not every cube sorted
    doc = yaml.safe_load(out.read_text())
    messages = [e["message"] for e in doc["events"]]
    deferred = [m for m in messages if "deferred until the others are picked" in m]
    assert doc["deferrals"] == len(deferred) >= 1
    first_defer = messages.index(deferred[0])
    skipped_at = [i for i, m in enumerate(messages) if m.endswith("; skipped") or "skipped" in m.split(":")[-1]]
    assert all(i > first_defer for i in skipped_at)  # nothing given up before it was deferred
    assert doc["collisions"] == [] and doc["pushes"] == []
    assert [c["fate"] for c in doc["cubes"]] == ["skipped", "skipped"]
    assert all(c["detail"] for c in doc["cubes"])


def test_the_panda_deadlock_is_pushed_apart_and_sorted(run_cli, tmp_path) -> None:
    # the same scene on the Panda's wide fingers: a push separates the two cubes, then both are sorted
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "panda", "--scenario", "pair", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and doc["collisions"] == []
    assert len(doc["pushes"]) >= 1 and doc["deferrals"] >= 1
    assert [c["fate"] for c in doc["cubes"]] == ["sorted"] * 2
    assert any(c["pushes"] and c["summary"].endswith("then sorted") for c in doc["cubes"])


def test_close_cubes_that_a_grasp_at_another_yaw_reaches_are_neither_deferred_nor_pushed(run_cli, tmp_path) -> None:
    """The Panda's random 19 (issue 13's leftover): its best grasps put a finger on the neighbour. Until
    2026-12-25 the pick's search re-routed those grasps until its checks were spent, and the loop deferred both
    cubes and pushed one; a grasp at another yaw was free all along."""
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "panda", "--scenario", "random", "--seed", "19", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and doc["collisions"] == []
    assert doc["pushes"] == [] and doc["deferrals"] == 0
    assert [c["fate"] for c in doc["cubes"]] == ["sorted"] * 3


def test_a_cube_with_no_place_on_its_pad_is_put_back_down_and_skipped(cell, monkeypatch) -> None:
    """A pad with no free place (many cubes of one colour) no longer ends the run with an exception: the cube
    is released where it was grasped, reported as skipped, and the others are sorted."""
    from wsort.errors import UnreachableError
    from wsort.motion.planner import MotionPlanner
    from wsort.sim.episode import run_sort

    real = MotionPlanner.plan_place

    def full_blue(self, q_start, pad_color, *args, **kwargs):
        if pad_color == "blue":
            raise UnreachableError("placing on the blue pad", "no free slot reachable inside the joint limits")
        return real(self, q_start, pad_color, *args, **kwargs)

    monkeypatch.setattr(MotionPlanner, "plan_place", full_blue)
    res = run_sort(cell, "ABC")
    fates = {c.color: f for c, f in zip(res.cubes, res.fates, strict=True)}
    assert fates["blue"].fate == "skipped" and "no place on the blue pad" in fates["blue"].detail
    assert fates["red"].fate == fates["green"].fate == "sorted"
    assert res.collisions == ()
    blue = next(c for c in res.cubes if c.color == "blue")
    assert abs(blue.final[0] - blue.start[0]) < 0.003 and abs(blue.final[1] - blue.start[1]) < 0.003  # left where it was
