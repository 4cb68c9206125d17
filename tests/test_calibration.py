"""``wsort calibrate``: accuracy on held-out points, the course's model form, the file, failures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.calibration import (
    apply_model,
    fit_model,
    load_calibration,
    run_calibration,
    save_calibration,
    spread_points,
)
from wsort.config import Cell
from wsort.resources import calib_path
from wsort.sim.capture import capture_sim
from wsort.vision import detect, load_vision


@pytest.fixture(scope="module")
def default_run():
    from wsort.config import load_cell

    return run_calibration(load_cell(), points=5)


def test_default_method_five_points_is_sub_millimetre(default_run) -> None:
    err = default_run.errors_mm["homography"]
    assert default_run.calibration.model.method == "homography"
    assert len(err) >= 8
    assert err.mean() <= 1.0 and err.max() <= 2.0, err


def test_distorted_lens_undistorted_detections_stay_accurate(cell: Cell) -> None:
    run = run_calibration(cell, points=5, distortion=(-0.25, 0.05))
    err = run.errors_mm["homography"]
    assert err.mean() <= 1.5, err
    # the known intrinsics are stored so that pixels are undistorted the same way when used
    assert run.calibration.model.dist == (-0.25, 0.05)


def test_five_points_are_the_corners_and_the_centre(cell: Cell) -> None:
    pts = spread_points(cell, 5)
    a = cell.recognition_area
    assert {tuple(np.round(p, 3)) for p in pts[:4]} == {
        (round(x, 3), round(y, 3)) for x in (a.x[0] + 0.02, a.x[1] - 0.02) for y in (a.y[0] + 0.02, a.y[1] - 0.02)}
    np.testing.assert_allclose(pts[4], a.center, atol=0.012)
    assert len({tuple(p) for p in spread_points(cell, 9)}) == 9


def test_regression_is_the_course_model_two_1d_fits_and_round_trips(default_run, tmp_path: Path) -> None:
    uv, xy = default_run.calibration.fit_uv, default_run.calibration.fit_xy
    params = fit_model("regression", uv, xy)
    k1, b1 = np.polyfit(uv[:, 1], xy[:, 0], 1)  # x = k1 v + b1
    k2, b2 = np.polyfit(uv[:, 0], xy[:, 1], 1)  # y = k2 u + b2
    np.testing.assert_allclose(params, [[k1, b1], [k2, b2]], rtol=1e-9, atol=1e-12)
    # x depends on v only and y on u only
    a = apply_model("regression", params, np.array([[100.0, 200.0], [400.0, 200.0]]))
    assert a[0, 0] == pytest.approx(a[1, 0])
    # the file keeps the coefficients exactly and the course-compatible pairs
    from dataclasses import replace

    from wsort.calibration import PixelToTable

    cal = replace(default_run.calibration, model=PixelToTable("regression", params))
    path = save_calibration(cal, tmp_path / "cal.yaml")
    doc = yaml.safe_load(path.read_text())
    assert doc["method"] == "regression"
    np.testing.assert_allclose(doc["reg_x"], [k1, b1], rtol=1e-9)
    np.testing.assert_allclose(doc["reg_y"], [k2, b2], rtol=1e-9)
    back = load_calibration(path)
    np.testing.assert_allclose(back.model.params, params, rtol=1e-10)
    np.testing.assert_allclose(back.pixel_to_table(uv), cal.pixel_to_table(uv), atol=1e-12)


def test_detect_with_calibration_gives_table_positions_within_2mm(cell: Cell, default_run, tmp_path: Path) -> None:
    save_calibration(default_run.calibration, tmp_path / "cal.yaml")
    cal = load_calibration(tmp_path / "cal.yaml")
    vision = load_vision(calib_path("vision.yaml"))
    for seed in (0, 1, 2):
        frame = capture_sim(cell, "random", seed, cubes=5)
        dets = detect(frame.image, vision, to_table=cal.pixel_to_table)
        assert len(dets) == len(frame.truth)
        for c in frame.truth:
            best = min(np.linalg.norm(np.subtract(d.table_xy, c.position[:2])) for d in dets if d.color == c.color)
            assert best < 0.002, (seed, c)


def test_cli_calibrate_writes_the_file_and_a_comparison(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "cal.yaml"
    r = run_cli("calibrate", "--points", "4", "--method", "affine", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert doc["version"] == 1 and doc["method"] == "affine" and len(doc["fit_points"]) == 4
    assert set(doc["comparison_mm"]) == {"homography", "affine", "regression"}
    assert doc["heldout"]["mean_mm"] < 1.0 and len(doc["heldout"]["points"]) == 8
    assert "published" in r.out and "held-out" in r.out


def test_unseen_cube_stops_with_a_clear_error_and_keeps_the_old_file(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "cal.yaml"
    out.write_text("previous: calibration\n")
    blind = tmp_path / "vision.yaml"
    doc = yaml.safe_load(calib_path("vision.yaml").read_text())
    doc["colors"].pop("red")  # thresholds that cannot see the red calibration cube
    blind.write_text(yaml.safe_dump(doc))
    r = run_cli("calibrate", "--vision", blind, "--out", out)
    assert r.exit_code == 2 and "not detected in 3 captures" in r.err
    assert r.err.strip().count("\n") == 0
    assert out.read_text() == "previous: calibration\n"


def test_bad_calibration_file_names_the_key(run_cli, tmp_path: Path) -> None:
    bad = tmp_path / "cal.yaml"
    bad.write_text("version: 1\nmethod: homography\nparams: [[1, 0], [0, 1]]\ncamera: {}\ncapture_pose: {q: [], tool_position: [0, 0, 0]}\n")
    with pytest.raises(Exception, match="params: expected a 3x3 matrix"):
        load_calibration(bad)
    img = tmp_path / "img.png"
    r = run_cli("capture", "--out", img)
    r = run_cli("detect", img, "--calib", bad)
    assert r.exit_code == 2 and "params" in r.err and str(bad) in r.err
    r = run_cli("calibrate", "--method", "magic")
    assert r.exit_code == 2 and "--method" in r.err
