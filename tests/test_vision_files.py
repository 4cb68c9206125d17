"""vision.yaml refuses contradictions; the course's file imports as it is; merging; detect -v; a crowded scene."""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path

import pytest
import yaml

from wsort.camera import Frame
from wsort.config import Cell, load_cell
from wsort.errors import ConfigError
from wsort.sim.capture import capture_sim
from wsort.vision import (
    ColorRange,
    VisionConfig,
    auto_tune,
    canonical_hues,
    detect,
    detect_all,
    import_ros,
    load_vision,
    roi_from_frame,
    save_vision,
)
from wsort.vision.geometry import cube_area_from_pose
from wsort.vision.merge import merge_vision

COURSE_FILE = "red: {hmax: 40, hmin: 0}\nblue: {hmax: 230, hmin: 160}\ngreen: {hmax: 140, hmin: 60}\n" \
              "image: {ROI_x: 56, ROI_y: 71, ROI_wdith: 529, ROI_height: 337, reg_x: [0.1, 0.2], reg_y: [0.3, 0.4]}\n"
GOOD = """version: 1
roi: {x: 56, y: 71, width: 529, height: 337}
colors:
  red: {hmin_deg: 347.3, hmax_deg: 12.7, smin: 118, smax: 255, vmin: 41, vmax: 255}
  green: {hmin_deg: 115.0, hmax_deg: 142.0, smin: 114, smax: 255, vmin: 41, vmax: 255}
"""


@cache
def _cell() -> Cell:
    return load_cell()


def _tune(f: Frame) -> VisionConfig:
    assert f.T_camera_to_base is not None
    cfg, _ = auto_tune(f.image, roi_from_frame(f, _cell()), canonical_hues=canonical_hues(_cell().colors),
                       cube_area_px=cube_area_from_pose(f.camera, f.T_camera_to_base, _cell()),
                       expected=list(_cell().colors))
    return cfg


def _truth_uv(f: Frame) -> list[tuple[str, float, float]]:
    assert f.T_camera_to_base is not None
    return [(c.color, *f.camera.project([[c.position[0], c.position[1], c.position[2] + 0.01]],
                                        f.T_camera_to_base, distort=True)[0]) for c in f.truth]


def _all_found(f: Frame, cfg: VisionConfig, tol_px: float = 1.0) -> bool:
    dets = detect(f.image, cfg)
    truth = _truth_uv(f)
    if len(dets) != len(truth):
        return False
    return all(any(d.color == c and math.hypot(d.u - u, d.v - v) <= tol_px for d in dets) for c, u, v in truth)


@pytest.mark.parametrize(("text", "key", "problem"), [
    (GOOD + "  blue: {hmin_deg: 130.0, hmax_deg: 250.0, smin: 100, smax: 255, vmin: 41, vmax: 255}\n",
     "colors.blue", "overlaps colors.green"),
    (GOOD + "  blue: {hmin_deg: 220.0, hmax_deg: 220.0, smin: 100, smax: 255, vmin: 41, vmax: 255}\n",
     "colors.blue", "is empty"),
    (GOOD + "  blue: {hmin_deg: 220.3, hmax_deg: 220.6, smin: 100, smax: 255, vmin: 41, vmax: 255}\n",
     "colors.blue", "holds no hue level"),
    (GOOD + "  red: {hmin_deg: 340.0, hmax_deg: 10.0, smin: 100, smax: 255, vmin: 41, vmax: 255}\n",
     "colors.red", "duplicate colour"),
    (GOOD + "  Green: {hmin_deg: 200.0, hmax_deg: 210.0, smin: 100, smax: 255, vmin: 41, vmax: 255}\n",
     "colors.Green", "duplicate colour"),
    (GOOD.replace("smin: 118,", "smin: 118, hue_tolerance: 3,"), "colors.red.hue_tolerance", "unknown key"),
    (GOOD + "cube: {area_px: 1024.0, area_ration: [0.6, 1.45]}\n", "cube.area_ration", "unknown key"),
    (GOOD + "colours: {}\n", "colours", "unknown key"),
])
def test_contradictions_are_refused(tmp_path: Path, run_cli, text: str, key: str, problem: str) -> None:
    path = tmp_path / "vision.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_vision(path)
    assert str(path) in str(exc.value) and key in str(exc.value) and problem in str(exc.value), str(exc.value)
    r = run_cli("detect", "--capture", "--vision", path, "--out", tmp_path / "d.yaml")
    assert r.exit_code == 2 and len(r.err.strip().splitlines()) == 1 and key in r.err, r.output


def test_hue_boxes_apart_in_s_or_v_do_not_overlap(tmp_path: Path) -> None:
    path = tmp_path / "vision.yaml"
    path.write_text(GOOD + "  dark_green: {hmin_deg: 115.0, hmax_deg: 142.0, smin: 114, smax: 255, vmin: 0, vmax: 40}\n")
    assert list(load_vision(path).colors) == ["red", "green", "dark_green"]
    bad = load_vision(path).with_color("lime", ColorRange(100.0, 120.0))
    with pytest.raises(ConfigError, match="colors.lime: overlaps colors.green"):
        save_vision(bad, tmp_path / "other.yaml")
    assert not (tmp_path / "other.yaml").exists()


def test_the_course_file_imports_as_it_is(tmp_path: Path) -> None:
    ros = tmp_path / "vision_config.yaml"
    ros.write_text(COURSE_FILE)
    res = import_ros(ros)
    assert res.hue_scale == 360 and any("inferred: 360" in n for n in res.notes)
    red = res.config.colors["red"]
    assert red.wraps and (red.hmin_deg, red.hmax_deg) == (340.0, 40.0)
    assert any("made to wrap" in n for n in res.notes)
    assert (res.config.colors["blue"].hmin_deg, res.config.colors["blue"].hmax_deg) == (160.0, 230.0)
    kept = import_ros(ros, wrap=False)
    assert not kept.config.colors["red"].wraps and any("does not wrap" in n for n in kept.notes)
    ros.write_text("red: {hmax: 10, hmin: 170}\nimage: {ROI_x: 0, ROI_y: 0, ROI_width: 64, ROI_height: 48}\n")
    assert import_ros(ros).hue_scale == 180


def test_the_course_file_detects_every_cube_of_12_neutral_scenes_and_red_under_cold_light(tmp_path: Path) -> None:
    ros = tmp_path / "vision_config.yaml"
    ros.write_text(COURSE_FILE)
    cfg = import_ros(ros).config
    for seed in range(12):
        f = capture_sim(_cell(), "random", seed, "neutral")
        assert _all_found(f, cfg), seed
    # cold light: red's hue falls just below 360, which the wrapped range holds ...
    cold = capture_sim(_cell(), "random", 1, "cold")
    assert _all_found(cold, cfg)
    # ... and without the wrap the import says red will be missed
    assert any("red" in n and "does not wrap" in n for n in import_ros(ros, wrap=False).notes)


def test_cli_import_with_no_options_merges_and_notes(run_cli, tmp_path: Path) -> None:
    ros, out = tmp_path / "vision_config.yaml", tmp_path / "vision.yaml"
    ros.write_text(COURSE_FILE)
    out.write_text(GOOD.replace("green:", "yellow:").replace("115.0", "45.0").replace("142.0", "58.0"))
    r = run_cli("tune-hsv", "--import-ros", ros, "--out", out)
    assert r.exit_code == 0, r.output
    assert "inferred: 360" in r.out and "made to wrap" in r.out and "kept yellow" in r.out
    assert list(load_vision(out).colors) == ["red", "yellow", "blue", "green"]
    r = run_cli("tune-hsv", "--import-ros", ros, "--out", out, "--replace")
    assert r.exit_code == 0, r.output
    assert list(load_vision(out).colors) == ["red", "blue", "green"]


def test_merge_keeps_other_colours_and_drops_a_contradicting_one() -> None:
    old = VisionConfig((0, 0, 10, 10), {"red": ColorRange(340, 20), "yellow": ColorRange(45, 70),
                                        "purple": ColorRange(250, 290)})
    new = VisionConfig((1, 1, 9, 9), {"red": ColorRange(345, 15, 120), "blue": ColorRange(215, 260)})
    m = merge_vision(old, new)
    assert list(m.config.colors) == ["red", "yellow", "blue"] and m.config.roi == (1, 1, 9, 9)
    assert m.updated == ("red",) and m.kept == ("yellow",) and m.added == ("blue",)
    assert m.dropped and m.dropped[0].startswith("purple")
    assert list(merge_vision(old, new, replace=True).config.colors) == ["red", "blue"]


def _spawned(cubes: list) -> Frame:
    from wsort.sim import SimWorld

    with SimWorld(_cell(), "neutral", scenario=None) as world:
        for pl in cubes:
            world.spawn_cube(pl)
        world.step(24)
        world.set_arm(world.capture_configuration())
        return world.capture()


def test_crowded_simulated_scene_of_15_cubes_is_tuned_and_detected_exactly() -> None:
    """15 cubes (the random scenario's gaps fit fewer): a jittered 3 x 5 grid, seeded."""
    import numpy as np

    from wsort.config import CubePlacement

    rng = np.random.default_rng(15)
    colours = ["red", "green", "blue"] * 5
    rng.shuffle(colours)
    cubes = [CubePlacement(colours[3 * j + i], 0.155 + 0.065 * i + rng.uniform(-0.006, 0.006),
                           -0.12 + 0.06 * j + rng.uniform(-0.006, 0.006), float(rng.uniform(0, math.pi / 2)))
             for i in range(3) for j in range(5)]
    f = _spawned(cubes)
    assert len(f.truth) == 15
    cfg = _tune(f)
    assert set(cfg.colors) == {"red", "green", "blue"}
    assert _all_found(f, cfg)


def test_detect_all_says_why_a_blob_is_not_a_cube() -> None:
    import cv2
    import numpy as np

    f = capture_sim(_cell(), "ABC", 0, "neutral")
    cfg = _tune(f)
    img = f.image.copy()
    cv2.circle(img, (320, 300), 18, (200, 25, 25), -1)  # a red bottle cap, as wide as a cube
    cv2.line(img, (120, 380), (260, 390), (200, 25, 25), 7)  # a red pen
    rep = detect_all(img, cfg)
    assert len(rep.detections) == 3
    reasons = [r.reason for r in rep.rejected]
    assert any("corners" in r for r in reasons) and any("sides" in r or "area" in r for r in reasons), reasons
    assert [d.color for d in rep.detections] == [d.color for d in detect(img, cfg)]
    assert isinstance(rep.rejected[0].u, float) and np.isfinite(rep.rejected[0].v)


@pytest.mark.parametrize("where", ["after", "before"])
def test_cli_detect_verbose_lists_rejected_blobs(run_cli, tmp_path: Path, where: str) -> None:
    import cv2

    f = capture_sim(_cell(), "ABC", 0, "neutral")
    img = f.image.copy()
    cv2.circle(img, (320, 300), 18, (200, 25, 25), -1)
    png = tmp_path / "cap.png"
    f.__class__(img, f.camera, f.T_camera_to_base, f.T_tool_to_base, f.q).save(png)
    vision = tmp_path / "vision.yaml"
    save_vision(_tune(f), vision)
    args = ["detect", png, "--vision", vision, "--out", tmp_path / "d.yaml"]
    r = run_cli(*(args + ["-v"] if where == "after" else ["-v"] + args))
    assert r.exit_code == 0, r.output
    assert "not taken for cubes" in r.output and "corners" in r.output
    assert yaml.safe_load((tmp_path / "d.yaml").read_text())["detections"]


def test_cli_auto_names_a_missing_colour_and_merges(run_cli, tmp_path: Path) -> None:
    from wsort.config import CubePlacement

    frame = _spawned([CubePlacement("red", 0.20, 0.05, 0.3), CubePlacement("blue", 0.25, -0.06, 0.1)])
    png, out = tmp_path / "two.png", tmp_path / "vision.yaml"
    frame.save(png)
    out.write_text(GOOD)
    r = run_cli("tune-hsv", png, "--auto", "--out", out)
    assert r.exit_code == 0, r.output
    assert "green: expected by the cell but not in this image" in r.err
    cfg = load_vision(out)
    assert list(cfg.colors) == ["red", "green", "blue"]  # green kept from the file, red updated, blue added
    assert cfg.colors["green"].hmin_deg == 115.0
    r = run_cli("tune-hsv", png, "--auto", "--out", out, "--replace")
    assert r.exit_code == 0 and list(load_vision(out).colors) == ["red", "blue"], r.output
