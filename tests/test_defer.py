"""Blocked cubes: a cube no path reaches now is deferred behind the others, not skipped at once; when every cube
left is blocked, one is pushed apart (tests/test_push.py) or, with pushing off, each is skipped with its reason
and stays an obstacle (no contact with it)."""

from __future__ import annotations

import yaml


def test_a_blocked_cube_is_deferred_and_a_deadlock_skipped_without_contact(run_cli, tmp_path) -> None:
    # random seed 19: the Panda's wide fingers reach neither of two close cubes at their yaws
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "panda", "--scenario", "random", "--seed", "19", "--max-pushes", "0", "--out", out)
    assert r.exit_code == 1, r.output  # not every cube sorted
    doc = yaml.safe_load(out.read_text())
    messages = [e["message"] for e in doc["events"]]
    deferred = [m for m in messages if "deferred until the others are picked" in m]
    assert doc["deferrals"] == len(deferred) >= 1
    first_defer = messages.index(deferred[0])
    skipped_at = [i for i, m in enumerate(messages) if m.endswith("; skipped") or "skipped" in m.split(":")[-1]]
    assert all(i > first_defer for i in skipped_at)  # nothing given up before it was deferred
    assert doc["collisions"] == [] and doc["pushes"] == []
    fates = [c["fate"] for c in doc["cubes"]]
    assert fates.count("sorted") == 1 and fates.count("skipped") == 2
    assert all(c["detail"] for c in doc["cubes"] if c["fate"] == "skipped")


def test_the_panda_deadlock_is_pushed_apart_and_sorted(run_cli, tmp_path) -> None:
    # the same scene (issue 13's leftover, 61/63 cubes): a push separates the two cubes, then both are sorted
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--robot", "panda", "--scenario", "random", "--seed", "19", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] and doc["collisions"] == []
    assert len(doc["pushes"]) >= 1 and doc["deferrals"] >= 1
    assert [c["fate"] for c in doc["cubes"]] == ["sorted"] * 3
    assert any(c["pushes"] and c["summary"].endswith("then sorted") for c in doc["cubes"])
