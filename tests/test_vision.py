"""Vision: thresholds, auto-tuning, detection against simulator ground truth, and the two commands.

Every capture is rendered once (cached); thresholds come from ``auto_tune`` on one neutral ABC capture,
exactly as ``wsort tune-hsv --auto`` produces them.
"""

from __future__ import annotations

import dataclasses
import json
import math
from functools import cache
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from wsort.camera import Frame
from wsort.config import Cell, CubePlacement, load_cell
from wsort.errors import ConfigError, InputError
from wsort.sim.capture import capture_sim
from wsort.vision import (
    ColorRange,
    Detection,
    VisionConfig,
    auto_tune,
    canonical_hues,
    detect,
    import_ros,
    load_detections,
    load_vision,
    roi_from_frame,
    save_vision,
)
from wsort.vision.split import split_squares

LIGHTINGS = ("neutral", "warm", "cold", "dim")
SCENES = [("ABC", 0), ("BCD", 0), ("E", 0)] + [("random", s) for s in range(20)]
MAX_CENTRE_ERROR_PX = 1.0
MAX_YAW_ERROR_DEG = 3.0
EDGE = 0.02  # [m]


# ------------------------------------------------------------------------------------------- helpers


@cache
def _cell() -> Cell:
    return load_cell()


@cache
def capture(scenario: str, seed: int, lighting: str) -> Frame:
    return capture_sim(_cell(), scenario, seed, lighting)


@cache
def tuned() -> VisionConfig:
    """Thresholds from one neutral ABC image, ROI from its camera pose (what tune-hsv --auto does)."""
    from wsort.vision.geometry import cube_area_from_pose

    f = capture("ABC", 0, "neutral")
    assert f.T_camera_to_base is not None
    cfg, _ = auto_tune(f.image, roi_from_frame(f, _cell()), canonical_hues=canonical_hues(_cell().colors),
                       cube_area_px=cube_area_from_pose(f.camera, f.T_camera_to_base, _cell()),
                       expected=list(_cell().colors))
    return cfg


def truth_uv(frame: Frame) -> np.ndarray:
    """Projected top-face centres of the ground-truth cubes, shape (N, 2)."""
    assert frame.T_camera_to_base is not None
    return np.array([frame.camera.project(np.array(c.position) + [0, 0, EDGE / 2], frame.T_camera_to_base,
                                          distort=True)[0] for c in frame.truth])


def yaw_error_deg(a_deg: float, b_deg: float) -> float:
    d = (a_deg - b_deg) % 90.0
    return min(d, 90.0 - d)


def score(frame: Frame, dets: list[Detection]) -> tuple[float, float]:
    """Worst centre error [px] and yaw error [deg]; asserts one detection per cube of the right colour."""
    uv = truth_uv(frame)
    assert len(dets) == len(frame.truth), f"{len(dets)} detections for {len(frame.truth)} cubes: {dets}"
    used: set[int] = set()
    worst_px = worst_deg = 0.0
    for c, p in zip(frame.truth, uv, strict=True):
        dist = [math.hypot(d.u - p[0], d.v - p[1]) for d in dets]
        j = int(np.argmin(dist))
        assert j not in used, "two cubes matched the same detection"
        used.add(j)
        assert dets[j].color == c.color, f"cube at {p} is {c.color}, detected as {dets[j].color}"
        worst_px = max(worst_px, dist[j])
        worst_deg = max(worst_deg, yaw_error_deg(dets[j].yaw_deg, math.degrees(c.yaw)))
    return worst_px, worst_deg


def exact_pixel_to_table(frame: Frame, height: float = EDGE):
    """The true pixel -> table mapping at top-face height (ray / plane intersection), for tests only."""
    assert frame.T_camera_to_base is not None
    T = frame.T_camera_to_base
    K = frame.camera.K

    def to_table(uv: np.ndarray) -> np.ndarray:
        und = frame.camera.undistort_pixels(uv)
        rays = np.linalg.solve(K, np.vstack([und.T, np.ones(len(und))])).T @ T[:3, :3].T
        s = (height - T[2, 3]) / rays[:, 2]
        return (T[:3, 3] + rays * s[:, None])[:, :2]

    return to_table


def touching_scene(cell: Cell, cubes: list[CubePlacement], lighting: str = "neutral") -> Frame:
    from wsort.sim import SimWorld

    with SimWorld(cell, lighting, scenario=None) as world:
        for pl in cubes:
            world.spawn_cube(pl)
        world.step(24)
        world.set_arm(world.capture_configuration())
        return world.capture()


def row(color: str, cx: float, cy: float, yaw: float, offsets: list[tuple[float, float]]) -> list[CubePlacement]:
    """Cubes of one colour at ``offsets`` (in cube edges, in the cubes' own frame) from (cx, cy) [m]."""
    c, s = math.cos(yaw), math.sin(yaw)
    return [CubePlacement(color, cx + EDGE * (c * a - s * b), cy + EDGE * (s * a + c * b), yaw) for a, b in offsets]


# ------------------------------------------------------------------------------------------- the matrix

_worst: dict[tuple[str, str, int], tuple[float, float]] = {}


@pytest.mark.parametrize("lighting", LIGHTINGS)
@pytest.mark.parametrize(("scenario", "seed"), SCENES, ids=[f"{s}-{n}" for s, n in SCENES])
def test_detect_matrix(scenario: str, seed: int, lighting: str) -> None:
    """Every cube, right colour, no false detections, centre within 1 px and yaw within 3 deg."""
    f = capture(scenario, seed, lighting)
    px, deg = score(f, detect(f.image, tuned()))
    _worst[(lighting, scenario, seed)] = (px, deg)
    assert px <= MAX_CENTRE_ERROR_PX
    assert deg <= MAX_YAW_ERROR_DEG


def test_matrix_worst_case(capsys: pytest.CaptureFixture[str]) -> None:
    """The worst figures over all 92 captures (printed with -s; reuses the matrix's captures)."""
    for lighting in LIGHTINGS:
        for scenario, seed in SCENES:
            if (lighting, scenario, seed) not in _worst:
                f = capture(scenario, seed, lighting)
                _worst[(lighting, scenario, seed)] = score(f, detect(f.image, tuned()))
    px = max(v[0] for v in _worst.values())
    deg = max(v[1] for v in _worst.values())
    with capsys.disabled():
        print(f"\nvision matrix: {len(_worst)} captures, worst centre error {px:.3f} px, worst yaw error {deg:.2f} deg")
    assert len(_worst) == len(LIGHTINGS) * len(SCENES)
    assert px <= MAX_CENTRE_ERROR_PX and deg <= MAX_YAW_ERROR_DEG


def test_table_mapping_gives_positions_and_the_same_yaw() -> None:
    f = capture("random", 4, "neutral")
    to_table = exact_pixel_to_table(f)
    plain = detect(f.image, tuned())
    mapped = detect(f.image, tuned(), to_table)
    assert [d.color for d in plain] == [d.color for d in mapped]
    for a, b in zip(plain, mapped, strict=True):
        assert b.table_xy is not None and a.table_xy is None
        assert yaw_error_deg(a.yaw_deg, b.yaw_deg) < 0.05  # the default axes are the capture pose's
    for c in f.truth:
        d = min(mapped, key=lambda d: math.hypot(d.table_xy[0] - c.position[0], d.table_xy[1] - c.position[1]))
        assert math.hypot(d.table_xy[0] - c.position[0], d.table_xy[1] - c.position[1]) < 0.0007  # [m]


def test_empty_table_and_pads_give_no_detection(cell: Cell) -> None:
    f = touching_scene(cell, [])
    assert detect(f.image, tuned()) == []
    # even with the ROI opened to the whole image, the pads are not taken for cubes
    whole = dataclasses.replace(tuned(), roi=(0, 0, 640, 480))
    assert detect(f.image, whole) == []


def test_default_roi_holds_the_recognition_area_and_excludes_the_pads(cell: Cell) -> None:
    f = capture("ABC", 0, "neutral")
    x, y, w, h = roi_from_frame(f, cell)
    assert f.T_camera_to_base is not None
    a = cell.recognition_area
    # cube corners at the very edge of the area, at top-face height, are inside
    r = EDGE * math.sqrt(2) / 2
    corners = np.array([(cx, cy, EDGE) for cx in (a.x[0] - r, a.x[1] + r) for cy in (a.y[0] - r, a.y[1] + r)])
    uv = f.camera.project(corners, f.T_camera_to_base)
    assert np.all((uv[:, 0] >= x) & (uv[:, 0] < x + w) & (uv[:, 1] >= y) & (uv[:, 1] < y + h))
    for pad in cell.pads.values():
        pc = np.array([(px, py, 0.001) for px in pad.area.x for py in pad.area.y])
        puv = f.camera.project(pc, f.T_camera_to_base)
        overlap_u = min(puv[:, 0].max(), x + w) - max(puv[:, 0].min(), x)
        overlap_v = min(puv[:, 1].max(), y + h) - max(puv[:, 1].min(), y)
        assert overlap_u <= 0 or overlap_v <= 0, f"pad {pad.color} overlaps the ROI"


# ------------------------------------------------------------------------------------------- touching cubes

TOUCHING = {
    "two-aligned": row("red", 0.22, 0.0, 0.0, [(0, 0), (0, 1)]),
    "two-rotated-30": row("green", 0.20, -0.05, math.radians(30), [(0, 0), (1, 0)]),
    "two-different-yaw": [CubePlacement("blue", 0.17, 0.05, 0.3), CubePlacement("blue", 0.17 + 0.0215, 0.05, 0.0)],
    "three-in-a-row-20": row("blue", 0.24, 0.06, math.radians(20), [(-1, 0), (0, 0), (1, 0)]),
    "three-L": row("red", 0.18, -0.08, math.radians(6), [(0, 0), (1, 0), (0, 1)]),
}


@pytest.mark.parametrize("name", list(TOUCHING))
def test_touching_cubes_are_split(cell: Cell, name: str) -> None:
    f = touching_scene(cell, TOUCHING[name])
    px, deg = score(f, detect(f.image, tuned()))
    assert px <= MAX_CENTRE_ERROR_PX
    assert deg <= MAX_YAW_ERROR_DEG


def test_split_squares_synthetic() -> None:
    """Two and three drawn squares, touching, some rotated: centroids recovered to 0.3 px."""
    img = np.zeros((200, 300), np.uint8)
    centres = [(100.0, 100.0), (132.0, 100.0), (100.0, 132.0)]
    for cx, cy in centres:
        box = cv2.boxPoints(((cx, cy), (32, 32), 0.0))
        cv2.fillPoly(img, [np.round(box).astype(np.int32)], 255)
    rows_, cols = np.nonzero(img)
    pts = np.stack([cols, rows_], axis=1).astype(float)
    labels = split_squares(pts, 3)
    found = sorted(tuple(pts[labels == j].mean(axis=0)) for j in range(3))
    for (u, v), (cu, cv_) in zip(found, sorted(centres), strict=True):
        assert math.hypot(u - cu + 0.5, v - cv_ + 0.5) < 0.3 or math.hypot(u - cu, v - cv_) < 0.8


# ------------------------------------------------------------------------------------------- colours are data


def test_a_fourth_colour_needs_only_data(cell: Cell) -> None:
    """Add yellow to the cell: auto-tune finds and names four colours, detection finds the yellow cube."""
    cell4 = dataclasses.replace(cell, colors={**cell.colors, "yellow": (0.85, 0.80, 0.10, 1.0)})
    cubes = [CubePlacement("yellow", 0.20, 0.05, 0.4), CubePlacement("red", 0.25, -0.06, 0.1),
             CubePlacement("green", 0.17, -0.02, 0.9), CubePlacement("blue", 0.27, 0.09, 1.2)]
    f = touching_scene(cell4, cubes)
    cfg, rep = auto_tune(f.image, roi_from_frame(f, cell4), canonical_hues=canonical_hues(cell4.colors))
    assert set(cfg.colors) == {"red", "green", "blue", "yellow"}
    px, deg = score(f, detect(f.image, cfg))
    assert px <= MAX_CENTRE_ERROR_PX and deg <= MAX_YAW_ERROR_DEG


# ------------------------------------------------------------------------------------------- auto-tune


def test_auto_tune_ranges_hold_their_cluster_and_exclude_the_others() -> None:
    f = capture("ABC", 0, "neutral")
    cfg, rep = auto_tune(f.image, roi_from_frame(f, _cell()), canonical_hues=canonical_hues(_cell().colors))
    assert [c.name for c in rep.colors] == ["red", "green", "blue"]  # hue order
    for c in rep.colors:
        assert c.range.contains_hue(c.mean_hue_deg)
        assert c.range.contains_hue(c.span_deg[0]) and c.range.contains_hue(c.span_deg[1])
        assert c.margin_deg is not None and c.margin_deg > 30.0
        assert c.pixels > 1000  # top face ~1024 px plus the visible sides
        for other in rep.colors:
            if other.name != c.name:
                assert not c.range.contains_hue(other.mean_hue_deg)
        # the floors sit between the table (S 12) and the cubes (S > 200)
        assert 60 < c.range.smin < 200
        assert 0 < c.range.vmin < 80
    assert 950 < rep.cube_area_px < 1100


def test_auto_tune_without_colour_is_an_error(cell: Cell) -> None:
    from wsort.errors import DetectionError

    f = touching_scene(cell, [])
    with pytest.raises(DetectionError, match="no"):
        auto_tune(f.image, roi_from_frame(f, cell))


# ------------------------------------------------------------------------------------------- files


def test_vision_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "vision.yaml"
    save_vision(tuned(), path)
    back = load_vision(path)
    assert back.roi == tuned().roi
    assert list(back.colors) == list(tuned().colors)
    for name, rng in tuned().colors.items():
        assert back.colors[name] == dataclasses.replace(rng, hmin_deg=round(rng.hmin_deg, 2),
                                                        hmax_deg=round(rng.hmax_deg, 2))
    assert yaml.safe_load(path.read_text())["version"] == 1


def _write_vision(path: Path, edit) -> Path:
    """The tuned configuration written to ``path``, with ``edit`` applied to its YAML data."""
    save_vision(tuned(), path)
    data = yaml.safe_load(path.read_text())
    edit(data)
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(("edit", "key", "problem"), [
    (lambda d: d["colors"]["red"].pop("smin"), "colors.red.smin", "missing"),
    (lambda d: d["colors"]["green"].update(hmax_deg=400), "colors.green.hmax_deg", "out of range"),
    (lambda d: d["colors"]["blue"].update(vmin=300), "colors.blue.vmin", "out of range"),
    (lambda d: d["colors"]["blue"].update(smin=200, smax=100), "colors.blue", "above"),
    (lambda d: d["roi"].update(width=0), "roi.width", "out of range"),
    (lambda d: d.pop("roi"), "roi", "missing"),
    (lambda d: d.update(colors={}), "colors", "no colours"),
    (lambda d: d.update(version=2), "version", "unsupported"),
])
def test_bad_vision_file_names_file_and_key(tmp_path: Path, edit, key: str, problem: str) -> None:
    path = _write_vision(tmp_path / "vision.yaml", edit)
    with pytest.raises(ConfigError) as exc:
        load_vision(path)
    assert str(path) in str(exc.value) and key in str(exc.value) and problem in str(exc.value)


def test_roi_outside_the_image_is_an_input_error() -> None:
    f = capture("ABC", 0, "neutral")
    with pytest.raises(InputError, match="does not overlap"):
        detect(f.image, dataclasses.replace(tuned(), roi=(700, 10, 50, 50)))
    with pytest.raises(InputError, match="empty"):
        detect(f.image, dataclasses.replace(tuned(), roi=(10, 10, 0, 50)))


def test_import_ros(tmp_path: Path) -> None:
    ros = tmp_path / "vision_config.yaml"
    ros.write_text("red: {hmax: 10, hmin: 170}\ngreen: {hmax: 80, hmin: 50, smin: 90}\n"
                   "blue: {hmax: 130, hmin: 100}\n"
                   "image: {ROI_x: 200, ROI_y: 100, ROI_wdith: 300, ROI_height: 250, reg_x: [0.1, 0.2], "
                   "reg_y: [0.3, 0.4]}\n")
    res = import_ros(ros, 180)
    cfg = res.config
    assert cfg.roi == (200, 100, 300, 250)
    assert cfg.colors["red"].hmin_deg == 340.0 and cfg.colors["red"].hmax_deg == 20.0 and cfg.colors["red"].wraps
    assert (cfg.colors["green"].hmin_deg, cfg.colors["green"].hmax_deg, cfg.colors["green"].smin) == (100.0, 160.0, 90)
    assert any("reg_x" in s for s in res.ignored) and any("red.smin" in s for s in res.defaulted)
    ros.write_text("red: {hmax: 20, hmin: 0}\nimage: {ROI_x: 0, ROI_y: 0, ROI_width: 64, ROI_height: 48}\n")
    assert import_ros(ros, 255).config.colors["red"].hmax_deg == pytest.approx(20 * 360 / 255, abs=0.01)
    ros.write_text("red: {hmax: 200, hmin: 0}\nimage: {ROI_x: 0, ROI_y: 0, ROI_width: 64, ROI_height: 48}\n")
    with pytest.raises(ConfigError, match="red.hmax"):
        import_ros(ros, 180)


# ------------------------------------------------------------------------------------------- the commands


@pytest.fixture(scope="module")
def neutral_png(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A neutral ABC capture on disk, with its sidecar (what `wsort capture` writes)."""
    png = tmp_path_factory.mktemp("vision") / "abc.png"
    capture("ABC", 0, "neutral").save(png)
    return png


def test_cli_tune_auto_writes_what_the_library_finds(run_cli, neutral_png: Path, tmp_path: Path) -> None:
    out, prev = tmp_path / "vision.yaml", tmp_path / "preview.png"
    r = run_cli("tune-hsv", neutral_png, "--auto", "--out", out, "--preview", prev)
    assert r.exit_code == 0, r.output
    cfg = load_vision(out)
    assert cfg.roi == tuned().roi
    assert {n: (c.hmin_deg, c.hmax_deg, c.smin, c.vmin) for n, c in cfg.colors.items()} == {
        n: (round(c.hmin_deg, 2), round(c.hmax_deg, 2), c.smin, c.vmin) for n, c in tuned().colors.items()}
    assert "produced by: wsort tune-hsv" in out.read_text()
    assert "margin" in r.out and "red" in r.out
    img = cv2.imread(str(prev))
    assert img is not None and img.shape[1] == 2 * 640 and img.shape[0] > 2 * 480  # 4 tiles with labels


def test_cli_manual_keeps_other_colours(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "vision.yaml"
    save_vision(tuned(), out)
    r = run_cli("tune-hsv", "--color", "yellow", "--hmin", "45", "--hmax", "70", "--smin", "90", "--out", out)
    assert r.exit_code == 0, r.output
    r = run_cli("tune-hsv", "--color", "red", "--hmin", "350", "--hmax", "10", "--roi", "10,20,300,200", "--out", out)
    assert r.exit_code == 0, r.output
    cfg = load_vision(out)
    assert list(cfg.colors) == ["red", "green", "blue", "yellow"]
    assert cfg.colors["yellow"] == ColorRange(45.0, 70.0, 90, 255, 40, 255)
    assert (cfg.colors["red"].hmin_deg, cfg.colors["red"].hmax_deg, cfg.colors["red"].smin) == (
        350.0, 10.0, tuned().colors["red"].smin)
    assert cfg.colors["green"] == load_vision(out).colors["green"] == dataclasses.replace(
        tuned().colors["green"], hmin_deg=round(tuned().colors["green"].hmin_deg, 2),
        hmax_deg=round(tuned().colors["green"].hmax_deg, 2))
    assert cfg.roi == (10, 20, 300, 200)


def test_cli_import_ros(run_cli, tmp_path: Path) -> None:
    ros, out = tmp_path / "vision_config.yaml", tmp_path / "vision.yaml"
    ros.write_text("red: {hmax: 40, hmin: 0}\nimage: {ROI_x: 1, ROI_y: 2, ROI_wdith: 300, ROI_height: 200}\n")
    r = run_cli("tune-hsv", "--import-ros", ros, "--hue-scale", "360", "--out", out)
    assert r.exit_code == 0, r.output
    cfg = load_vision(out)
    assert cfg.roi == (1, 2, 300, 200) and cfg.colors["red"].hmax_deg == 40.0
    r = run_cli("tune-hsv", "--import-ros", ros, "--hue-scale", "200", "--out", out)
    assert r.exit_code == 2 and "--hue-scale" in r.err


def test_cli_detect_writes_yaml_annotation_and_json(run_cli, neutral_png: Path, tmp_path: Path) -> None:
    vision, out, ann = tmp_path / "vision.yaml", tmp_path / "det.yaml", tmp_path / "ann.png"
    save_vision(tuned(), vision)
    r = run_cli("detect", neutral_png, "--vision", vision, "--out", out, "--annotate", ann)
    assert r.exit_code == 0, r.output
    dets = load_detections(out)
    f = capture("ABC", 0, "neutral")
    px, _ = score(f, dets)
    assert px <= MAX_CENTRE_ERROR_PX
    assert yaml.safe_load(out.read_text())["version"] == 1
    img = cv2.imread(str(ann))
    assert img is not None and img.shape == (480, 640, 3)
    assert not np.array_equal(img, cv2.imread(str(neutral_png)))
    r = run_cli("detect", neutral_png, "--vision", vision, "--out", out, "--json")
    assert r.exit_code == 0, r.output
    doc = json.loads(r.out)
    assert [d["color"] for d in doc["detections"]] == [d.color for d in dets]


def test_cli_detect_capture(run_cli, tmp_path: Path) -> None:
    vision, out = tmp_path / "vision.yaml", tmp_path / "det.yaml"
    save_vision(tuned(), vision)
    r = run_cli("detect", "--capture", "--scenario", "random", "--seed", "5", "--lighting", "dim",
                "--vision", vision, "--out", out)
    assert r.exit_code == 0, r.output
    px, deg = score(capture("random", 5, "dim"), load_detections(out))
    assert px <= MAX_CENTRE_ERROR_PX and deg <= MAX_YAW_ERROR_DEG


def test_cli_detect_with_calibration(run_cli, neutral_png: Path, tmp_path: Path,
                                     monkeypatch: pytest.MonkeyPatch) -> None:
    """--calib feeds the calibration's pixel_to_table (a stand-in with the exact mapping here)."""
    import wsort.calibration as calibration

    f = capture("ABC", 0, "neutral")

    class Exact:
        def pixel_to_table(self, uv: np.ndarray) -> np.ndarray:
            return exact_pixel_to_table(f)(uv)

    monkeypatch.setattr(calibration, "load_calibration", lambda path: Exact())
    monkeypatch.setattr(calibration, "check_valid_for", lambda *a, **k: None)  # the stand-in has no capture pose
    vision, out = tmp_path / "vision.yaml", tmp_path / "det.yaml"
    save_vision(tuned(), vision)
    r = run_cli("detect", neutral_png, "--vision", vision, "--calib", tmp_path / "cal.yaml", "--out", out)
    assert r.exit_code == 0, r.output
    for d in load_detections(out):
        c = next(c for c in f.truth if c.color == d.color)
        assert d.table_xy is not None
        assert math.hypot(d.table_xy[0] - c.position[0], d.table_xy[1] - c.position[1]) < 0.0007


@pytest.mark.parametrize(("args", "needle"), [
    (["detect", "{tmp}/missing.png", "--vision", "{vision}"], "missing.png: image file not found"),
    (["detect", "{tmp}/garbage.png", "--vision", "{vision}"], "garbage.png: not a readable image"),
    (["detect", "{png}", "--vision", "{tmp}/nope.yaml"], "nope.yaml: file not found"),
    (["detect", "{png}", "--vision", "{bad}"], "colors.red.smin: missing"),
    (["detect", "{png}", "--vision", "{badrange}"], "colors.green.hmax_deg: 400.0 is out of range"),
    (["detect", "--vision", "{vision}"], "give an IMAGE or --capture"),
    (["tune-hsv", "{png}", "--roi", "10,10,0,5", "--out", "{vision}"], "--roi"),
    (["tune-hsv", "{png}", "--auto", "--roi", "700,10,50,50", "--out", "{vision}"], "does not overlap"),
    (["tune-hsv", "--color", "red", "--hmin", "500", "--hmax", "10", "--out", "{vision}"], "--hmin"),
    (["tune-hsv", "--color", "pink", "--hmin", "300", "--out", "{vision}"], "needs both --hmin and --hmax"),
    (["tune-hsv", "--auto", "--out", "{vision}"], "--auto needs an IMAGE"),
])
def test_cli_bad_input_is_one_line_and_exit_2(run_cli, neutral_png: Path, tmp_path: Path, args: list[str],
                                              needle: str) -> None:
    vision = tmp_path / "vision.yaml"
    save_vision(tuned(), vision)
    before = vision.read_bytes()
    (tmp_path / "garbage.png").write_bytes(b"not a png at all")
    bad = _write_vision(tmp_path / "bad.yaml", lambda d: d["colors"]["red"].pop("smin"))
    badrange = _write_vision(tmp_path / "badrange.yaml", lambda d: d["colors"]["green"].update(hmax_deg=400))
    subs = {"{tmp}": str(tmp_path), "{vision}": str(vision), "{png}": str(neutral_png), "{bad}": str(bad),
            "{badrange}": str(badrange)}
    argv = []
    for a in args:
        for k, v in subs.items():
            a = a.replace(k, v)
        argv.append(a)
    r = run_cli(*argv)
    assert r.exit_code == 2, r.output
    assert needle in r.err, r.err
    assert len(r.err.strip().splitlines()) == 1, r.err
    assert "Traceback" not in r.output
    assert vision.read_bytes() == before  # an existing vision.yaml is untouched by a failed run


def test_failed_write_leaves_the_old_file_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import wsort.config.io

    path = tmp_path / "vision.yaml"
    save_vision(tuned(), path)
    before = path.read_bytes()

    def boom(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(wsort.config.io.os, "replace", boom)
    with pytest.raises(InputError, match="cannot write"):
        save_vision(tuned().with_color("yellow", ColorRange(45, 70)), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["vision.yaml"]


def test_shipped_vision_file_detects_the_matrix_sample() -> None:
    """calib/vision.yaml (committed) loads, says how it was made, and detects a few captures."""
    from wsort.resources import project_root

    path = project_root() / "calib" / "vision.yaml"
    assert "produced by: wsort tune-hsv" in path.read_text()
    cfg = load_vision(path)
    for scenario, seed, lighting in [("BCD", 0, "dim"), ("random", 7, "warm"), ("random", 11, "cold")]:
        f = capture(scenario, seed, lighting)
        px, deg = score(f, detect(f.image, cfg))
        assert px <= MAX_CENTRE_ERROR_PX and deg <= MAX_YAW_ERROR_DEG
