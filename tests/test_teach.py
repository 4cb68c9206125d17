"""Issue 15, the learning half: the scene camera calibrated by the arm, teach -> rules.yaml -> sort --rules through
the real entry point (physics-scored), and bad inputs as one line with exit code 2."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from wsort.calibration.scene import load_scene_calibration
from wsort.config import get_scenario, load_cell
from wsort.sim.teach_scene import scene_cell, teach_layout

SEED = 1  # a deterministic teaching scene of the wx250s (three containers, one of them behind the robot's base)


def test_scene_camera_calibrated_by_the_arm(run_cli, tmp_path):
    out = tmp_path / "scene.yaml"
    res = run_cli("calibrate", "--camera", "scene", "--out", out)
    assert res.exit_code == 0, res.output
    assert "published: ARTag markers" in res.out
    cal = load_scene_calibration(out, robot="wx250s")
    err = cal.heldout_error_mm
    assert len(err) >= 6 and len(cal.fit_points) >= 20
    assert err.mean() <= 2.0 and err.max() <= 5.0, err  # issue 15's target, held-out points the fit never saw
    # the fitted pose against the camera's design pose in the cell data (the fit never saw it)
    T_design = load_cell().scene_camera.T_camera_to_cell()
    assert np.linalg.norm(cal.T_camera_to_cell[:3, 3] - T_design[:3, 3]) < 0.005
    doc = yaml.safe_load(out.read_text())
    assert doc["heldout"]["max_mm"] == pytest.approx(err.max(), abs=1e-3)


def test_teaching_layout_is_seeded_and_valid():
    cell = load_cell()
    scn = get_scenario(cell, "teach")
    a, b = teach_layout(scene_cell(cell, scn), scn, SEED), teach_layout(scene_cell(cell, scn), scn, SEED)
    assert a == b and a != teach_layout(scene_cell(cell, scn), scn, SEED + 1)
    assert sorted(a.assignment) == ["blue", "green", "red"] and sorted(a.assignment.values()) == [0, 1, 2]
    area = cell.recognition_area
    for box in a.containers:
        lo, hi = scn.container_size
        assert all(lo - 1e-9 <= s <= hi + 1e-9 for s in box.size)
        assert not any(area.contains(x, y) for x in box.x for y in box.y)  # outside the recognition area
    for pl, drop in zip(a.demo, a.drops, strict=True):
        assert area.contains(pl.x, pl.y) and a.container_of(pl.color).contains(*drop, margin=0.02)
    assert [c.color for c in a.sort].count("yellow") == 1


def test_teach_then_sort_by_the_taught_rules(run_cli, tmp_path):
    rules = tmp_path / "rules.yaml"
    record = tmp_path / "teach.yaml"
    rrd = tmp_path / "teach.rrd"
    res = run_cli("teach", "--seed", SEED, "--out", rules, "--results", record, "--rerun", rrd)
    assert res.exit_code == 0, res.output
    from wsort.sim.rrd_summary import summarize

    s = summarize(rrd)  # the recording, read back: every frame the learner saw and every event
    frames = yaml.safe_load(record.read_text())["frames"]
    assert s["scene_camera/image"].rows == frames >= 10
    assert s["teach/events"].rows == len(yaml.safe_load(record.read_text())["events"])
    assert len([e for e in s if e.startswith("world/learned/")]) == 3
    doc = yaml.safe_load(rules.read_text())
    assert sorted(r["color"] for r in doc["rules"]) == ["blue", "green", "red"]
    cell = load_cell()
    scn = get_scenario(cell, "teach")
    layout = teach_layout(scene_cell(cell, scn), scn, SEED)
    for r in doc["rules"]:
        assert r["learned"]["how"] == "demonstration" and r["shape"] == "cube"
        true_drop = layout.drops[[p.color for p in layout.demo].index(r["color"])]
        assert math.dist(r["learned"]["drop"], true_drop) < 0.01  # within 1 cm of the true release
        box = layout.container_of(r["color"])
        cx, cy = r["place"]["center"]
        assert box.contains(cx, cy)  # the learned extent is the container's
    events = yaml.safe_load(record.read_text())["events"]
    states = [e["state"] for e in events]
    assert states[0] == "direct control" and states[-1] == "done"
    for state in ("waiting", "grabbing", "carrying", "releasing", "learning"):  # the published six states
        assert states.count(state) >= 3 or state == "waiting", (state, states)
    out = tmp_path / "results.yaml"
    res = run_cli("sort", "--scenario", "teach", "--seed", SEED, "--rules", rules, "--out", out)
    assert res.exit_code == 0, res.output
    got = yaml.safe_load(out.read_text())
    taught = [c for c in got["cubes"] if c["color"] != "yellow"]
    assert len(taught) == 3 and all(c["sorted"] for c in taught)
    for c in taught:  # physics: in the container the demonstrator used for that colour
        assert layout.container_of(c["color"]).contains(*c["final"][:2])
    assert len(got["unknown"]) == 1 and got["unknown"][0].startswith("yellow cube")
    yellow = next(c for c in got["cubes"] if c["color"] == "yellow")
    assert math.dist(yellow["start"][:2], yellow["final"][:2]) < 0.003  # skipped, left where it was
    assert got["collisions"] == []


def test_teaching_scene_without_rules_and_bad_inputs_are_one_line(run_cli, tmp_path):
    res = run_cli("sort", "--scenario", "teach", "--out", tmp_path / "r.yaml")
    assert res.exit_code == 2 and "--rules" in res.err and len(res.err.strip().splitlines()) == 1
    res = run_cli("teach", "--scenario", "ABC", "--out", tmp_path / "rules.yaml")
    assert res.exit_code == 2 and "not a teaching scenario" in res.err
    bad = tmp_path / "scene.yaml"
    bad.write_text("version: 1\nrobot: wx250s\ncamera: {K: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], size: [640, 480]}\n"
                   "T_camera_to_cell: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n")
    res = run_cli("teach", "--scene-calib", bad, "--out", tmp_path / "rules.yaml")
    assert res.exit_code == 2 and "T_camera_to_cell" in res.err and len(res.err.strip().splitlines()) == 1
    cell = tmp_path / "cell.yaml"
    text = (load_cell().source).read_text().replace("  hfov_deg: 52.0", "  hfov_deg: 52.0\n  fov: 3")
    cell.write_text(text)
    res = run_cli("calibrate", "--camera", "scene", "--cell", cell, "--out", tmp_path / "s.yaml")
    assert res.exit_code == 2 and "scene_camera.fov" in res.err and len(res.err.strip().splitlines()) == 1
    res = run_cli("calibrate", "--camera", "ceiling")
    assert res.exit_code == 2 and "--camera" in res.err
