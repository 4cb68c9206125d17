"""The simulated cell and ``wsort capture``: geometry of the image, determinism, sidecar, errors."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from wsort.camera import Frame, load_frame
from wsort.config import Cell, CubePlacement, get_scenario
from wsort.sim import SimWorld
from wsort.sim.capture import capture_sim
from wsort.sim.scenarios import placements


def top_face_centroid(frame: Frame, uv_guess: np.ndarray, half: int = 30) -> tuple[np.ndarray, float]:
    """Centroid [px] and area of the brightest saturated blob (a cube's top face) near ``uv_guess``."""
    hsv = cv2.cvtColor(frame.image, cv2.COLOR_RGB2HSV)
    u0, v0 = (int(round(c)) for c in uv_guess)
    win = hsv[v0 - half:v0 + half, u0 - half:u0 + half].astype(float)
    sat = win[..., 1] > 90
    top = sat & (win[..., 2] > 0.85 * np.percentile(win[..., 2][sat], 95))
    n, _, stats, cent = cv2.connectedComponentsWithStats(top.astype(np.uint8))
    k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    return cent[k] + [u0 - half, v0 - half], float(stats[k, cv2.CC_STAT_AREA])


CASES = [("ABC", 0), ("BCD", 0), ("E", 0)] + [("random", s) for s in range(4)]


@pytest.mark.parametrize(("scenario", "seed"), CASES)
def test_cubes_appear_where_the_camera_model_projects_them(cell: Cell, scenario: str, seed: int) -> None:
    frame = capture_sim(cell, scenario, seed)
    assert frame.T_camera_to_base is not None and frame.truth
    for cube in frame.truth:
        # the camera sees the top face; its centre lies half an edge above the cube's centre
        top = np.array(cube.position) + [0.0, 0.0, cell.cube.edge / 2]
        uv = frame.camera.project(top, frame.T_camera_to_base)[0]
        centroid, area = top_face_centroid(frame, uv)
        assert np.linalg.norm(centroid - uv) < 2.0, (cube, uv, centroid)
        assert 700 < area < 1300


def test_capture_pose_looks_straight_down_at_the_recognition_area(cell: Cell) -> None:
    frame = capture_sim(cell, "ABC")
    assert frame.T_camera_to_base is not None and frame.T_tool_to_base is not None
    np.testing.assert_allclose(frame.T_tool_to_base[:3, 3], cell.robot.file.capture.position, atol=1e-4)
    np.testing.assert_allclose(frame.T_camera_to_base[:3, 2], [0, 0, -1], atol=1e-4)
    area = cell.recognition_area
    corners = np.array([[x, y, 0.0] for x in area.x for y in area.y])
    uv = frame.camera.project(corners, frame.T_camera_to_base)
    assert np.all(uv[:, 0] > 0) and np.all(uv[:, 0] < cell.camera.width - 1)
    assert np.all(uv[:, 1] > 0) and np.all(uv[:, 1] < cell.camera.height - 1)


def test_same_scenario_and_seed_give_the_same_image_byte_for_byte(run_cli, tmp_path: Path) -> None:
    for name in ("a.png", "b.png"):
        r = run_cli("capture", "--scenario", "random", "--seed", "5", "--lighting", "warm", "--out", tmp_path / name)
        assert r.exit_code == 0, r.output
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    r = run_cli("capture", "--scenario", "random", "--seed", "6", "--lighting", "warm", "--out", tmp_path / "c.png")
    assert (tmp_path / "a.png").read_bytes() != (tmp_path / "c.png").read_bytes()


def test_capture_writes_png_and_sidecar_that_round_trip(run_cli, tmp_path: Path, cell: Cell) -> None:
    out = tmp_path / "cap.png"
    r = run_cli("capture", "--scenario", "BCD", "--lighting", "dim", "--out", out)
    assert r.exit_code == 0, r.output
    side = yaml.safe_load(out.with_suffix(".yaml").read_text())
    assert side["version"] == 1 and side["size"] == [640, 480] and side["lighting"] == "dim"
    assert [c["color"] for c in side["ground_truth"]] == ["blue", "red", "green"]
    frame = load_frame(out)
    assert frame.image.shape == (480, 640, 3)
    assert frame.T_camera_to_base is not None and frame.q is not None
    np.testing.assert_allclose(frame.camera.K[0, 0], 320 / math.tan(math.radians(30)), rtol=1e-6)
    np.testing.assert_allclose(frame.truth[0].position[:2], cell.points["B"], atol=1e-3)


def test_lighting_changes_what_the_camera_sees(cell: Cell) -> None:
    images = {name: capture_sim(cell, "ABC", lighting=name).image for name in ("neutral", "warm", "cold", "dim")}
    means = {k: v.reshape(-1, 3).mean(axis=0) for k, v in images.items()}
    assert means["dim"].sum() < 0.8 * means["neutral"].sum()
    assert means["warm"][0] - means["warm"][2] > means["neutral"][0] - means["neutral"][2] + 5  # warmer: more red
    assert means["cold"][2] - means["cold"][0] > means["neutral"][2] - means["neutral"][0] + 5  # colder: more blue


def test_random_scenario_is_seeded_inside_the_area_and_not_touching(cell: Cell) -> None:
    scn = get_scenario(cell, "random")
    for seed in range(20):
        cubes = placements(cell, scn, seed, count=5)
        assert cubes == placements(cell, scn, seed, count=5)
        for i, a in enumerate(cubes):
            assert cell.recognition_area.contains(a.x, a.y, margin=cell.cube.edge)
            for b in cubes[i + 1:]:
                assert math.hypot(a.x - b.x, a.y - b.y) > cell.cube.edge * math.sqrt(2)
    assert placements(cell, scn, 1) != placements(cell, scn, 2)


def test_sequential_scenario_shows_the_next_cube_once_the_previous_has_left(cell: Cell) -> None:
    with SimWorld(cell, scenario=get_scenario(cell, "E")) as world:
        assert [c.color for c in world.cubes] == ["blue"] and world.pending == 2
        world.step(10)
        assert len(world.cubes) == 1
        from wsort.sim._pybullet import p

        p.resetBasePositionAndOrientation(world.cubes[0].body, [0.12, -0.245, 0.01], [0, 0, 0, 1],
                                          physicsClientId=world.client)
        world.step(1)
        assert [c.color for c in world.cubes] == ["blue", "red"] and world.pending == 1


def test_fourth_colour_needs_only_data(cell: Cell) -> None:
    import dataclasses

    colors = dict(cell.colors, yellow=(0.85, 0.75, 0.1, 1.0))
    c2 = dataclasses.replace(cell, colors=colors)
    with SimWorld(c2) as world:
        world.spawn_cube(CubePlacement("yellow", 0.22, 0.0, 0.0))
        world.set_arm(world.capture_configuration())
        world.step(5)
        frame = world.capture()
    uv = frame.camera.project(np.array([0.22, 0.0, 0.02]), frame.T_camera_to_base)[0]
    r, g, b = frame.image[int(uv[1]), int(uv[0])]
    assert r > 150 and g > 120 and b < 60


# ------------------------------------------------------------------------------------ bad input


def test_unknown_scenario_is_one_line_and_exit_2(run_cli, tmp_path: Path) -> None:
    r = run_cli("capture", "--scenario", "XYZ", "--out", tmp_path / "x.png")
    assert r.exit_code == 2
    assert r.err.strip().count("\n") == 0 and "--scenario" in r.err and "ABC" in r.err
    assert "Traceback" not in r.output
    assert not (tmp_path / "x.png").exists()


def test_invalid_yaml_names_the_file(run_cli, tmp_path: Path) -> None:
    bad = tmp_path / "cell.yaml"
    bad.write_text("robot: [unclosed\n")
    r = run_cli("capture", "--cell", bad, "--out", tmp_path / "x.png")
    assert r.exit_code == 2 and str(bad) in r.err and "not valid YAML" in r.err
    assert r.err.strip().count("\n") == 0


def test_invalid_key_names_the_file_and_key(run_cli, tmp_path: Path) -> None:
    from wsort.resources import data_path

    doc = yaml.safe_load(data_path("cell.yaml").read_text())
    doc["table"]["thickness"] = "thick"
    bad = tmp_path / "cell.yaml"
    bad.write_text(yaml.safe_dump(doc))
    r = run_cli("capture", "--cell", bad, "--out", tmp_path / "x.png")
    assert r.exit_code == 2
    assert f"{bad}: table.thickness: expected a number" in r.err


def test_yaml_is_read_safely(run_cli, tmp_path: Path) -> None:
    bad = tmp_path / "cell.yaml"
    bad.write_text("!!python/object/apply:os.system ['echo pwned']\n")
    r = run_cli("capture", "--cell", bad, "--out", tmp_path / "x.png")
    assert r.exit_code == 2 and "not valid YAML" in r.err


def test_unwritable_output_folder_is_one_line_and_exit_2(run_cli, tmp_path: Path) -> None:
    r = run_cli("capture", "--out", tmp_path / "missing" / "x.png")
    assert r.exit_code == 2 and "does not exist" in r.err
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        import os

        if os.access(ro, os.W_OK):  # root ignores permissions: use a path under a file instead
            (tmp_path / "afile").write_text("")
            r = run_cli("capture", "--out", tmp_path / "afile" / "x.png")
        else:
            r = run_cli("capture", "--out", ro / "x.png")
        assert r.exit_code == 2 and "x.png" in r.err and r.err.strip().count("\n") == 0
    finally:
        ro.chmod(0o700)


def test_bad_option_value_is_one_line_and_exit_2(run_cli) -> None:
    r = run_cli("capture", "--seed", "abc")
    assert r.exit_code == 2 and "--seed" in r.err and r.err.strip().count("\n") == 0
    r = run_cli("capture", "--distortion", "0.1")
    assert r.exit_code == 2 and "--distortion" in r.err


def test_capture_from_a_video_file(run_cli, tmp_path: Path) -> None:
    src = tmp_path / "frame.png"
    cv2.imwrite(str(src), np.full((120, 160, 3), 90, np.uint8))
    r = run_cli("capture", "--camera", src, "--out", tmp_path / "real.png")
    assert r.exit_code == 0, r.output
    assert load_frame(tmp_path / "real.png").image.shape == (120, 160, 3)
    r = run_cli("capture", "--camera", tmp_path / "nothing.mp4", "--out", tmp_path / "real.png")
    assert r.exit_code == 2 and "--camera" in r.err


def test_python_dash_m_entry_point(tmp_path: Path) -> None:
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "wsort", "capture", "--scenario", "nope"], capture_output=True,
                         text=True, cwd=tmp_path)
    assert out.returncode == 2 and "unknown scenario" in out.stderr and "Traceback" not in out.stderr
    assert "pybullet build time" not in out.stdout + out.stderr
