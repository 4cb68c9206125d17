"""Viewing poses: where the wrist camera can look at a watched point other than from the capture pose.

In a sequential task (the course's scenario E) the next cube appears at one known point once the previous
one has left. The arm must see that point again after each release, but it need not fly back to the capture
pose to do it: any pose whose image holds the point, under a calibration that holds there, will do, and one
on the way from the pad back to the point costs less time.

:func:`view_candidates` spans the family: the capture pose's camera, translated over a grid
(:data:`VIEW_GRID_M`) and lowered (:data:`VIEW_HEIGHT_FRACTIONS`) at the same orientation, each reached by IK near the capture configuration, kept when the watched point's cube lies inside
the image by :data:`VIEW_MARGIN_PX`. Each carries the calibration carried to it through the kinematics
(:func:`wsort.calibration.transfer.transfer_model`) and the vision file's ROI moved to where the recognition
area now appears and its expected cube area scaled as the calibration says it grows. The loop takes the candidate of least bang-bang time from where the arm is, through the
view, to the watched point's grasp (:func:`best_view`); the task's best bound minimises over the same
candidates, so the choice cannot flatter the ratio.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.calibration.file import Calibration
from wsort.calibration.models import PixelToTable
from wsort.calibration.transfer import table_to_pixel, transfer_model
from wsort.errors import InputError, UnreachableError
from wsort.motion.limits import lower_bound_many
from wsort.motion.planner import MotionPlanner
from wsort.vision.thresholds import VisionConfig

VIEW_GRID_M = tuple(float(v) for v in np.round(np.arange(-0.15, 0.1501, 0.05), 4))  # [m] camera offsets per axis
VIEW_HEIGHT_FRACTIONS = (1.0, 0.85, 0.7, 0.55, 0.45)  # camera heights over the top faces, x the capture pose's
VIEW_MARGIN_PX = 12.0  # [px] the watched cube's corners stay this far inside the image
ROI_MARGIN_M = 0.01  # [m] the ROI covers the recognition area grown by this on each side


@dataclass(frozen=True)
class ViewPose:
    """One viewing pose.

    Attributes:
        q: Arm configuration [rad].
        offset_xy: The camera's offset from its capture-pose position, base frame [m].
        height_fraction: Its height over the cubes' top faces, as a fraction of the capture pose's.
        model: The pixel -> table map that holds there.
        vision: The vision configuration there (its ROI where the recognition area appears).
    """

    q: np.ndarray
    offset_xy: tuple[float, float]
    height_fraction: float
    model: PixelToTable
    vision: VisionConfig


def view_candidates(planner: MotionPlanner, calibration: Calibration, vision: VisionConfig,
                    watch_xy: tuple[float, float], q_capture: np.ndarray, grid_m: Sequence[float] = VIEW_GRID_M,
                    height_fractions: Sequence[float] = VIEW_HEIGHT_FRACTIONS) -> tuple[ViewPose, ...]:
    """Every pose of the family (module docstring) that sees ``watch_xy`` [m], capture pose first; ``()`` when
    the calibration cannot be carried (not a homography).
    """
    import itertools

    from wsort.vision.geometry import cube_area_from_map

    cell, kin = planner.cell, planner.kin
    edge = cell.cube.edge
    T_cap = kin.T_camera_to_base(q_capture)
    try:
        transfer_model(calibration.model, T_cap, T_cap, edge)
    except InputError:
        return ()
    T_cam_in_tool = np.linalg.inv(kin.T_tool_to_base(q_capture)) @ T_cap
    width, height = cell.camera.width, cell.camera.height
    wx, wy = watch_xy
    h = edge / 2 * np.sqrt(2.0)
    corners = np.array([(wx + a, wy + b) for a in (-h, h) for b in (-h, h)])
    area = cell.recognition_area
    area_corners = np.array([(x, y) for x in (area.x[0] - ROI_MARGIN_M, area.x[1] + ROI_MARGIN_M)
                             for y in (area.y[0] - ROI_MARGIN_M, area.y[1] + ROI_MARGIN_M)])
    uv_cap = table_to_pixel(calibration.model, np.array([watch_xy]))[0]
    area_cap = cube_area_from_map(calibration.model.pixel_to_table, (float(uv_cap[0]), float(uv_cap[1])), edge)
    lift = T_cap[2, 3] - edge  # the capture camera's height over the top faces [m]

    def visible(model: PixelToTable) -> bool:
        uv = table_to_pixel(model, corners)
        return bool(np.all(uv >= VIEW_MARGIN_PX) and np.all(uv[:, 0] <= width - VIEW_MARGIN_PX)
                    and np.all(uv[:, 1] <= height - VIEW_MARGIN_PX))

    out: list[ViewPose] = []
    for frac, dx, dy in itertools.product(height_fractions, grid_m, grid_m):
        T_cam = T_cap.copy()
        T_cam[:3, 3] += (dx, dy, (frac - 1.0) * lift)
        if not visible(transfer_model(calibration.model, T_cap, T_cam, edge)):  # cheap: before any IK
            continue
        sol = kin.solve(T_cam @ np.linalg.inv(T_cam_in_tool), q_capture)
        if sol is None:
            continue
        q = np.asarray(sol.q, dtype=float)
        model = transfer_model(calibration.model, T_cap, kin.T_camera_to_base(q), edge)
        if not visible(model):
            continue
        roi_uv = table_to_pixel(model, area_corners)
        u0, v0 = (int(c) for c in np.clip(np.floor(roi_uv.min(axis=0)), 0, None))
        u1, v1 = int(min(width, np.ceil(roi_uv[:, 0].max()))), int(min(height, np.ceil(roi_uv[:, 1].max())))
        uv_w = table_to_pixel(model, np.array([watch_xy]))[0]
        scale = cube_area_from_map(model.pixel_to_table, (float(uv_w[0]), float(uv_w[1])), edge) / area_cap
        cube = dataclasses.replace(vision.cube, area_px=vision.cube.area_px * scale)
        out.append(ViewPose(q, (float(dx), float(dy)), float(frac), model,
                            dataclasses.replace(vision, roi=(u0, v0, u1 - u0, v1 - v0), cube=cube)))
    return tuple(out)


def best_view(planner: MotionPlanner, views: Sequence[ViewPose], q_from: np.ndarray, watch_xy: tuple[float, float]
              ) -> ViewPose:
    """The view of least bang-bang time from ``q_from`` to it plus from it to the best grasp at ``watch_xy``
    (yaw 0: a cube's yaw is unknown until it is seen; its symmetry makes every 90 deg the same).

    Raises:
        UnreachableError: No view, or no grasp at the watched point.
    """
    if not views:
        raise UnreachableError("no viewing pose sees the watched point")
    Q = np.array([v.q for v in views])
    grasps = planner.grasp_goals(q_from, watch_xy[0], watch_xy[1], None, 0.0)
    to_view = lower_bound_many(q_from, Q, planner.vmax, planner.amax)
    onward = np.array([np.min(lower_bound_many(q, grasps, planner.vmax, planner.amax)) for q in Q])
    return views[int(np.argmin(to_view + onward))]


def describe_view(view: ViewPose) -> str:
    """``"the viewing pose 5 cm +x, 5 cm -y, 45 % of the capture height"`` for the event log."""
    dx, dy = view.offset_xy
    return (f"the viewing pose {100 * dx:+.0f} cm x, {100 * dy:+.0f} cm y, at {100 * view.height_fraction:.0f} % "
            "of the capture height")
