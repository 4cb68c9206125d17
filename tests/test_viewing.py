"""Viewing poses for a sequential task: the calibration carried through the kinematics, the family of poses,
and scenario E sorted in physics from them, with the viewing stops in both bounds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wsort.calibration import load_calibration
from wsort.calibration.models import PixelToTable
from wsort.calibration.transfer import plane_matrix, table_to_pixel, transfer_model
from wsort.camera import PinholeCamera
from wsort.config import load_cell
from wsort.errors import InputError
from wsort.motion.planner import MotionPlanner
from wsort.motion.viewing import best_view, view_candidates
from wsort.resources import calib_path
from wsort.sim.episode import run_sort
from wsort.vision import load_vision


def _exact_homography(K: np.ndarray, T_camera_to_base: np.ndarray, z: float) -> PixelToTable:
    return PixelToTable("homography", np.linalg.inv(K @ plane_matrix(T_camera_to_base, z)), K)


def test_transfer_is_exact_for_a_pinhole_camera() -> None:
    """A map exact at one pose, carried to another, is the other's exact map (the intrinsics cancel)."""
    cell = load_cell()
    planner = MotionPlanner(cell)
    kin, q_cap = planner.kin, planner.capture_configuration()
    cam = PinholeCamera.from_spec(cell.camera)
    T_cap = kin.T_camera_to_base(q_cap)
    T_view = T_cap.copy()
    T_view[:3, 3] += (0.04, -0.06, -0.15)
    z = cell.cube.edge
    moved = transfer_model(_exact_homography(cam.K, T_cap, z), T_cap, T_view, z)
    rng = np.random.default_rng(3)
    xy = rng.uniform((0.15, -0.12), (0.29, 0.12), size=(20, 2))
    uv = cam.project(np.column_stack([xy, np.full(len(xy), z)]), T_view)
    np.testing.assert_allclose(moved.pixel_to_table(uv), xy, atol=1e-9)
    np.testing.assert_allclose(table_to_pixel(moved, xy), uv, atol=1e-6)


def test_only_a_homography_can_be_carried() -> None:
    model = PixelToTable("affine", np.array([[0.0, 1e-3, 0.1], [1e-3, 0.0, 0.0]]))
    with pytest.raises(InputError, match="homography"):
        transfer_model(model, np.eye(4), np.eye(4), 0.02)
    cell = load_cell()
    planner = MotionPlanner(cell)
    cal = dataclasses.replace(load_calibration(calib_path("calibration.yaml")), model=model)
    assert view_candidates(planner, cal, load_vision(calib_path("vision.yaml")), cell.points["E"],
                           planner.capture_configuration()) == ()


def test_views_see_the_watched_cube_and_the_best_is_on_the_way() -> None:
    cell = load_cell()
    planner = MotionPlanner(cell)
    q_cap = planner.capture_configuration()
    cal, vision = load_calibration(calib_path("calibration.yaml")), load_vision(calib_path("vision.yaml"))
    E = cell.points["E"]
    views = view_candidates(planner, cal, vision, E, q_cap)
    assert len(views) > 20
    w, h = cell.camera.width, cell.camera.height
    for v in views:
        u, vv = table_to_pixel(v.model, np.array([E]))[0]
        x0, y0, rw, rh = v.vision.roi
        assert 0 <= x0 < u < x0 + rw <= w and 0 <= y0 < vv < y0 + rh <= h
        assert v.vision.cube.area_px >= vision.cube.area_px * 0.9  # lower: larger
    q_pad = planner.release_goals(q_cap, *cell.pads["blue"].area.center)[0]
    best = best_view(planner, views, q_pad, E)
    assert best.height_fraction < 1.0 and best.offset_xy[1] > 0  # lower than the capture pose, toward the blue pad


@pytest.mark.slow
def test_scenario_e_is_sorted_from_viewing_poses_with_their_stops_in_both_bounds() -> None:
    cell = load_cell()
    res = run_sort(cell, "E")
    assert res.success and res.collisions == ()
    views = [e for e in res.events if e.state == "capture" and "viewing pose" in e.message]
    assert len(views) >= 2  # after the first and the second release
    assert max(res.detection_error_mm) < 1.0
    # the viewing stops are counted by both bounds, and the best one is no higher than the run's own stops'
    assert 0 < res.lower_bound_best_s <= res.lower_bound_s + 1e-9 <= res.task_time_s
