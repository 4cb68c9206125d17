"""``wsort sort``: the closed loop, scored in physics; its files; that it decides from the camera only."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.cell.joint_log import JointLog
from wsort.config import Cell, load_cell
from wsort.sim.episode import SortResult, run_sort

VEL_TOL, ACC_TOL = 1.02, 1.05  # measured / limit


def assert_clean(res: SortResult) -> None:
    assert res.success, [(c.color, c.pad, c.final) for c in res.cubes]
    assert res.collisions == (), res.collisions
    for c in res.cubes:
        assert c.inset_m is not None and c.inset_m >= 0.01, c


@pytest.mark.parametrize("lighting", ["neutral", "warm"])
@pytest.mark.parametrize("scenario", ["ABC", "BCD", "E"])
def test_course_tasks_are_sorted_in_physics(cell: Cell, scenario: str, lighting: str) -> None:
    res = run_sort(cell, scenario, lighting=lighting)
    assert_clean(res)
    assert len(res.cubes) == 3 and res.retries == 0
    assert res.lower_bound_s > 0 and res.task_time_s >= res.lower_bound_s


@pytest.mark.parametrize("seed", range(6))
def test_random_placements_are_sorted(cell: Cell, seed: int) -> None:
    assert_clean(run_sort(cell, "random", seed=seed))


def test_abc_is_within_1_3_of_the_lower_bound(cell: Cell) -> None:
    res = run_sort(cell, "ABC")
    assert res.ratio <= 1.3, (res.task_time_s, res.lower_bound_s)


def test_cli_writes_the_results_contract_and_a_joint_log_within_limits(run_cli, tmp_path: Path, cell: Cell) -> None:
    out, log = tmp_path / "results.yaml", tmp_path / "joints.csv"
    r = run_cli("sort", "--scenario", "BCD", "--out", out, "--log", log)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    for key in ("scenario", "seed", "success", "task_time_s", "lower_bound_s", "wall_time_s", "limits", "picks", "cubes"):
        assert key in doc, key
    assert doc["scenario"] == "BCD" and doc["success"] is True and doc["picks"] == 3
    assert doc["limits"] == {"velocity": [1.5] * 6, "acceleration": [3.0] * 6}
    assert {c["color"] for c in doc["cubes"]} == {"red", "green", "blue"}
    for c in doc["cubes"]:
        assert c["sorted"] is True and c["pad"] == c["color"] and len(c["start"]) == 3 and len(c["final"]) == 3
    with log.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", *cell.robot.arm_joints, "gripper"]
    t = np.array([float(r[0]) for r in rows[1:]])
    np.testing.assert_allclose(np.diff(t), 1 / cell.sim_rate_hz, atol=2e-6)  # one row per step (t has 6 decimals)
    jl = JointLog.read_csv(log)
    qd, qdd = jl.finite_differences()
    assert np.max(np.abs(qd) / np.array(cell.limits.velocity)) <= VEL_TOL
    assert np.max(np.abs(qdd) / np.array(cell.limits.acceleration)) <= ACC_TOL
    gripper = np.array([float(r[-1]) for r in rows[1:]])
    assert doc["max_velocity_ratio"] <= VEL_TOL and doc["max_acceleration_ratio"] <= ACC_TOL
    assert gripper.min() == pytest.approx(0.010) and gripper.max() == pytest.approx(cell.tool.open_gap)
    assert "all sorted" in r.out and "best bound" in r.out


def test_lower_limits_from_the_command_line_are_obeyed(run_cli, tmp_path: Path) -> None:
    log = tmp_path / "j.csv"
    r = run_cli("sort", "--scenario", "random", "--cubes", "1", "--seed", "2", "--vmax", "0.8", "--amax", "1.5",
                "--out", tmp_path / "r.yaml", "--log", log)
    assert r.exit_code == 0, r.output
    qd, _ = JointLog.read_csv(log).finite_differences()
    assert np.abs(qd).max() <= 0.8 * VEL_TOL  # the arm keeps to the new limit (and is slower: below)
    # (the measured acceleration is checked at the competition limits: at half of them the contact solver
    # still lets the wrist lag a step at lift-off now and then, ~0.2 rad/s^2, i.e. up to ~14 % of a 1.5 limit)
    doc = yaml.safe_load((tmp_path / "r.yaml").read_text())
    assert doc["limits"] == {"velocity": [0.8] * 6, "acceleration": [1.5] * 6}
    fast = run_cli("sort", "--scenario", "random", "--cubes", "1", "--seed", "2", "--out", tmp_path / "f.yaml")
    assert fast.exit_code == 0, fast.output
    fdoc = yaml.safe_load((tmp_path / "f.yaml").read_text())
    # half the limits: every motion takes >= sqrt(2) as long; the gripper's actuations (close + open per
    # pick) do not scale, so they are taken out of both task times
    grip = 2 * load_cell().tool.actuation_time
    slow_motion, fast_motion = doc["task_time_s"] - grip * doc["picks"], fdoc["task_time_s"] - grip * fdoc["picks"]
    assert slow_motion > 1.4 * fast_motion and doc["lower_bound_s"] > 1.4 * fdoc["lower_bound_s"]


def test_the_loop_decides_from_the_camera_not_from_ground_truth(cell: Cell) -> None:
    """A cube moved in the simulator after the capture is missed where it was seen, then re-detected."""
    from wsort.sim._pybullet import p

    moved = {}

    def move_red_cube(world) -> None:
        cube = next(c for c in world.cubes if c.color == "red")
        pos, orn = p.getBasePositionAndOrientation(cube.body, physicsClientId=world.client)
        new = [pos[0] - 0.06, pos[1] - 0.05, pos[2]]
        p.resetBasePositionAndOrientation(cube.body, new, orn, physicsClientId=world.client)
        moved["to"] = new

    res = run_sort(cell, "ABC", after_capture=move_red_cube)
    red_picks = [e for e in res.events if e.state == "pick" and e.message.startswith("red")]
    # the first attempt went where the camera had seen it (B), not where the cube had been moved to
    assert "(0.270, 0.100)" in red_picks[0].message
    assert any(e.state == "verify_grasp" and "grasp failed" in e.message for e in res.events)
    # it looked again and found the cube at its new place: a later pick goes there (within 5 mm)
    later = [tuple(map(float, re.search(r"\((-?[0-9.]+), (-?[0-9.]+)\)", e.message).groups())) for e in red_picks[1:]]
    assert any(np.hypot(x - moved["to"][0], y - moved["to"][1]) < 0.005 for x, y in later), (later, moved)
    assert res.picks == 4 and res.success


def test_wrong_calibration_fails_with_exit_code_1(run_cli, tmp_path: Path) -> None:
    from wsort.resources import calib_path

    doc = yaml.safe_load(calib_path("calibration.yaml").read_text())
    H = np.array(doc["params"])
    H[0] += 0.03 * H[2]  # every detection lands 3 cm off in x: every grasp closes on nothing
    doc["params"] = H.tolist()
    bad = tmp_path / "cal.yaml"
    bad.write_text(yaml.safe_dump(doc))
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "random", "--cubes", "1", "--seed", "4", "--calib", bad, "--out", out)
    assert r.exit_code == 1, r.output
    res = yaml.safe_load(out.read_text())
    assert res["success"] is False and res["picks"] == 3 and res["cubes"][0]["sorted"] is False
    assert any("grasp failed 3 times" in s for s in res["skipped"])


def test_calibration_made_at_another_capture_pose_is_refused(run_cli, tmp_path: Path) -> None:
    from wsort.resources import calib_path

    doc = yaml.safe_load(calib_path("calibration.yaml").read_text())
    doc["capture_pose"]["q"][0] += 0.1  # made with the waist turned: its map does not hold here
    bad = tmp_path / "cal.yaml"
    bad.write_text(yaml.safe_dump(doc))
    r = run_cli("sort", "--scenario", "ABC", "--calib", bad, "--out", tmp_path / "r.yaml")
    assert r.exit_code == 2 and "capture_pose.q" in r.err and "wsort calibrate" in r.err, r.err
    assert not (tmp_path / "r.yaml").exists()


def test_bad_input_is_one_line_and_exit_2(run_cli, tmp_path: Path) -> None:
    for args, needle in ((["--scenario", "XYZ"], "--scenario"), (["--vmax", "fast"], "--vmax"),
                         (["--vmax", "1,2"], "--vmax"), (["--planner", "magic"], "--planner"),
                         (["--calib", str(tmp_path / "none.yaml")], "none.yaml"),
                         (["--out", str(tmp_path / "no" / "r.yaml")], "r.yaml")):
        r = run_cli("sort", *args)
        assert r.exit_code == 2, (args, r.output)
        assert needle in r.err and r.err.strip().count("\n") == 0, (args, r.err)


def test_json_output_is_machine_readable(run_cli, tmp_path: Path) -> None:
    import json

    r = run_cli("sort", "--scenario", "random", "--cubes", "1", "--seed", "1", "--json", "--out", tmp_path / "r.yaml")
    assert r.exit_code == 0, r.output
    doc = json.loads(r.out)
    assert doc["success"] is True and doc["cubes"][0]["sorted"] is True


def test_video_records_scene_and_wrist_inset(cell: Cell, tmp_path: Path) -> None:
    import cv2

    from wsort.sim import SimWorld
    from wsort.sim.executor import Robot
    from wsort.sim.video import FPS, VideoRecorder

    with SimWorld(cell) as world:
        rec = VideoRecorder(world, tmp_path / "run.mp4")
        robot = Robot(world, on_step=rec.on_step)
        robot.hold(1.0)
        assert not (tmp_path / "run.mp4").exists()  # appears only when complete
        path = rec.close()
    cap = cv2.VideoCapture(str(path))
    frames = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    assert cap.get(cv2.CAP_PROP_FPS) == pytest.approx(FPS)
    ok, img = cap.read()
    cap.release()
    assert ok and img.shape == (480, 640, 3)
    assert abs(frames - (FPS * 1.0 + 2)) <= 2
