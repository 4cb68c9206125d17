"""The Rerun recording of a run (``--rerun``), read back with rerun's own reader, and ``wsort view``."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wsort.config import Cell

pytest.importorskip("rerun", reason="the viz extra (rerun-sdk) is not installed")

from wsort.sim.rrd_summary import EntitySummary, summarize  # noqa: E402

STEP = 1 / 30 + 1e-6  # [s] poses are sampled at 30 Hz


def _check_recording(s: dict[str, EntitySummary], doc: dict, cell: Cell) -> None:
    """Every entity the recording promises, over the run's whole time range, and counts as in results.yaml."""
    events = doc["events"]
    t0, t1 = events[0]["t"], events[-1]["t"]
    arm = cell.robot.arm_joints
    timed = ["world/robot/upper_arm_link", "world/robot/gripper_link", "world/robot/left_finger_link",
             *[f"joints/{q}/{j}" for q in ("position", "velocity", "acceleration") for j in arm]]
    truth = [e for e in s if e.startswith("world/ground_truth/")]
    assert len(truth) == len(doc["cubes"])
    for ent in timed + truth:
        assert s[ent].t_min is not None and s[ent].t_max is not None, ent
        assert s[ent].t_min <= t0 + STEP and s[ent].t_max >= t1 - STEP, (ent, s[ent].t_min, s[ent].t_max, t0, t1)
    for ent in truth:  # marked as ground truth, for scoring only
        assert any("Boxes3D" in c for c in s[ent].components)
    for q in ("position", "velocity", "acceleration"):  # limits span the series
        for which in ("lower", "upper"):
            lim = s[f"joints/{q}/{arm[0]}/{which}"]
            assert lim.t_min is not None and lim.t_min <= t0 + STEP and lim.t_max >= t1 - STEP
    # link geometry (static), from the URDF
    assert s["world/robot/upper_arm_link/shape_0"].static > 0
    assert s["world/robot/base_link/shape_0"].static > 0
    # camera frames, detections, belief: one per capture
    captures = sum(1 for e in events if e["state"] == "capture" and e["message"] == "image taken")
    assert s["world/wrist_camera/image"].rows == captures
    assert s["world/scene_camera/image"].rows == captures  # the fixed scene camera's view at each capture
    assert s["world/wrist_camera/image/detections"].rows == captures
    assert s["world/belief/cubes"].rows == captures
    # the state machine: every event, picks as counted in results.yaml
    assert s["loop/events"].rows == len(events)
    assert s["loop/events"].texts == [f"[{e['state']}] {e['message']}" for e in events]
    assert s["loop/picks"].rows == doc["picks"]
    # each move planned and executed
    moves = {e.rsplit("/", 1)[0] for e in s if e.startswith("world/paths/")}
    assert len(moves) >= 2 * doc["picks"]
    for m in moves:
        assert s[f"{m}/planned"].rows == 1 and s[f"{m}/executed"].rows == 1
    # per cube: seen, picked, verified, placed (every cube here is sorted)
    tracks = [e for e in s if e.startswith("cubes/") and e.endswith("/milestones")]
    assert len(tracks) == len(doc["cubes"])
    for tr in tracks:
        words = [t.split(": ", 1)[1].split()[0] for t in s[tr].texts]
        assert words == ["seen", "picked:", "verified:", "placed"], s[tr].texts
    assert s["run/result"].rows == 1


def test_abc_recording_holds_every_entity(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim.episode import run_sort

    res = run_sort(cell, "ABC", rerun_path=tmp_path / "abc.rrd")
    assert res.success
    doc = res.to_yaml()
    _check_recording(summarize(tmp_path / "abc.rrd"), doc, cell)
    assert list(tmp_path.iterdir()) == [tmp_path / "abc.rrd"]  # no temporary file left


def test_random_scene_recording_through_the_cli(run_cli, tmp_path: Path, cell: Cell) -> None:
    out, rrd = tmp_path / "r.yaml", tmp_path / "random.rrd"
    r = run_cli("sort", "--scenario", "random", "--seed", "4", "--cubes", "2", "--out", out, "--rerun", rrd)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    _check_recording(summarize(rrd), doc, cell)
    v = run_cli("view", rrd, "--summary")
    assert v.exit_code == 0, v.output
    assert "world/wrist_camera/image" in v.out


def test_keep_rerun_drops_the_recording_of_a_successful_run(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim.episode import run_sort

    res = run_sort(cell, "random", seed=1, cubes=1, rerun_path=tmp_path / "x.rrd", keep_rerun=lambda r: not r.success)
    assert res.success and list(tmp_path.iterdir()) == []


def test_interrupted_run_keeps_an_existing_recording(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim.episode import run_sort

    path = tmp_path / "run.rrd"
    path.write_bytes(b"previous")

    def interrupt(ev: object) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sort(cell, "random", seed=1, cubes=1, rerun_path=path, on_event=interrupt)
    assert path.read_bytes() == b"previous" and list(tmp_path.iterdir()) == [path]


def test_calibration_recording(cell: Cell, tmp_path: Path) -> None:
    from wsort.calibration import run_calibration

    run = run_calibration(cell, points=2, holdout=1, method="regression", rerun_path=tmp_path / "cal.rrd")
    s = summarize(tmp_path / "cal.rrd")
    captures = sum(o.attempts for o in run.fit + run.heldout)
    assert s["world/wrist_camera/image"].rows == captures
    assert s["world/scene_camera/image"].rows == captures  # the fixed scene camera's view at each capture
    assert s["world/wrist_camera/image/detections"].rows == captures
    truth = [e for e in s if e.startswith("world/ground_truth/")]
    assert len(truth) == 3  # one cube per point, each placed and taken away
    assert s["loop/events"].rows >= 3 and any(t.startswith("[result]") for t in s["loop/events"].texts)
    assert s["world/robot/gripper_link"].rows > 0


def test_bad_rerun_path_is_one_line_and_exit_2(run_cli, tmp_path: Path) -> None:
    r = run_cli("sort", "--rerun", tmp_path / "run.mp4", "--out", tmp_path / "r.yaml")
    assert r.exit_code == 2 and "--rerun" in r.err and ".rrd" in r.err and len(r.err.strip().splitlines()) == 1
    r = run_cli("sort", "--rerun", tmp_path / "missing" / "run.rrd", "--out", tmp_path / "r.yaml")
    assert r.exit_code == 2 and "does not exist" in r.err


def test_view_says_how_to_get_the_viewer(run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import wsort.cli.view as view

    rrd = tmp_path / "x.rrd"
    r = run_cli("view", rrd)
    assert r.exit_code == 2 and "not found" in r.err
    rrd.write_bytes(b"")
    monkeypatch.setattr(view, "viewer_executable", lambda: None)
    r = run_cli("view", rrd)
    assert r.exit_code == 2 and "pip install 'wsort[viz]'" in r.err
    r = run_cli("view", tmp_path / "x.yaml")
    assert r.exit_code == 2 and ".rrd" in r.err


def test_view_starts_the_viewer_on_the_file(run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import wsort.cli.view as view

    rrd = tmp_path / "x.rrd"
    rrd.write_bytes(b"")
    fake = tmp_path / "rerun"
    seen = tmp_path / "args.txt"
    fake.write_text(f"#!/bin/sh\necho \"$@\" > {seen}\n")
    fake.chmod(0o755)
    monkeypatch.setattr(view, "viewer_executable", lambda: str(fake))
    monkeypatch.setenv("DISPLAY", "")
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if view.has_display():
        pytest.skip("this platform always has a display")
    r = run_cli("view", rrd)
    assert r.exit_code == 2 and "--web" in r.err  # headless: says what to do instead
    monkeypatch.setenv("DISPLAY", ":0")
    r = run_cli("view", rrd)
    assert r.exit_code == 0, r.output
    import time

    for _ in range(100):
        if seen.exists():
            break
        time.sleep(0.05)
    assert seen.read_text().strip() == str(rrd)


def test_without_rerun_installed_the_options_say_how_to_get_it(run_cli, tmp_path: Path,
                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "rerun", None)  # import rerun now raises ImportError
    for args in (("sort", "--rerun", tmp_path / "r.rrd", "--out", tmp_path / "r.yaml"),
                 ("calibrate", "--rerun", tmp_path / "c.rrd", "--out", tmp_path / "c.yaml"),
                 ("view", tmp_path / "c.rrd")):
        if args[0] == "view":
            (tmp_path / "c.rrd").write_bytes(b"")
            args = (*args, "--summary")
        r = run_cli(*args)
        assert r.exit_code == 2 and "pip install 'wsort[viz]'" in r.err and len(r.err.strip().splitlines()) == 1, args
    assert not (tmp_path / "r.yaml").exists()


def test_summary_of_a_file_that_is_not_a_recording(run_cli, tmp_path: Path) -> None:
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not a recording at all")
    r = run_cli("view", bad, "--summary")
    assert r.exit_code == 2 and "bad.rrd" in r.err and len(r.err.strip().splitlines()) == 1


def test_refused_input_leaves_no_recording_behind(run_cli, tmp_path: Path) -> None:
    from wsort.resources import calib_path

    doc = yaml.safe_load(calib_path("calibration.yaml").read_text())
    doc["capture_pose"]["q"][0] += 0.1  # made at another capture pose: refused before the run
    bad = tmp_path / "cal.yaml"
    bad.write_text(yaml.safe_dump(doc))
    r = run_cli("sort", "--calib", bad, "--out", tmp_path / "r.yaml", "--rerun", tmp_path / "r.rrd",
                "--video", tmp_path / "r.mp4")
    assert r.exit_code == 2, r.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cal.yaml"]  # no recording, video or temporary file


def test_a_failed_run_keeps_its_recording_up_to_the_error(cell: Cell, tmp_path: Path) -> None:
    from wsort.errors import PlanningError
    from wsort.sim.episode import run_sort

    def fail_after_detect(ev: object) -> None:
        if getattr(ev, "state", "") == "choose":
            raise PlanningError("injected")

    with pytest.raises(PlanningError):
        run_sort(cell, "random", seed=1, cubes=1, rerun_path=tmp_path / "f.rrd", video_path=tmp_path / "f.mp4",
                 on_event=fail_after_detect)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.rrd"]  # the video is not kept, the recording is
    s = summarize(tmp_path / "f.rrd")
    assert s["loop/events"].texts[-1] == "[error] PlanningError: injected"
    assert s["world/wrist_camera/image"].rows == 1
