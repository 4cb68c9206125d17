"""The region of interest from the camera's pose: the recognition area projected into the image.

The ROI must hold every cube in the recognition area, also one at its very edge, and leave out the
placement pads (saturated rectangles of the cube colours). It is the bounding box of the recognition area,
widened on the table by ``margin`` (default: a cube's half diagonal plus a few mm, capped at half the gap
to the nearest pad), projected at the table's height and at the cubes' top-face height.
"""

from __future__ import annotations

import math

import numpy as np

from wsort.camera import Frame
from wsort.config import Box2D, Cell
from wsort.errors import InputError

ROI_EXTRA_MARGIN_M = 0.001  # beyond a cube's half diagonal [m]


def _gap(a: Box2D, b: Box2D) -> float:
    """Distance between two axis-aligned boxes [m] (0 when they overlap)."""
    dx = max(b.x[0] - a.x[1], a.x[0] - b.x[1], 0.0)
    dy = max(b.y[0] - a.y[1], a.y[0] - b.y[1], 0.0)
    return math.hypot(dx, dy)


def roi_margin(cell: Cell) -> float:
    """Widening of the recognition area [m]: a cube's half diagonal, at most half the gap to a pad."""
    want = cell.cube.edge * math.sqrt(2) / 2 + ROI_EXTRA_MARGIN_M
    gaps = [_gap(cell.recognition_area, p.area) for p in cell.pads.values()]
    return min([want] + [g / 2 for g in gaps])


def roi_from_frame(frame: Frame, cell: Cell, margin: float | None = None) -> tuple[int, int, int, int]:
    """ROI (x, y, w, h) [px] of the recognition area seen in ``frame`` (needs ``T_camera_to_base``).

    Raises:
        InputError: The frame has no camera pose, or the area is not in view.
    """
    if frame.T_camera_to_base is None:
        raise InputError("ROI from the camera pose: the image has no T_camera_to_base in its sidecar")
    m = roi_margin(cell) if margin is None else margin
    a = cell.recognition_area
    corners = [(x, y, z) for x in (a.x[0] - m, a.x[1] + m) for y in (a.y[0] - m, a.y[1] + m)
               for z in (0.0, cell.cube.edge)]
    uv = frame.camera.project(np.array(corners), frame.T_camera_to_base, distort=True)
    W, H = frame.camera.width, frame.camera.height
    x0, y0 = max(int(math.floor(uv[:, 0].min())), 0), max(int(math.floor(uv[:, 1].min())), 0)
    x1, y1 = min(int(math.ceil(uv[:, 0].max())) + 1, W), min(int(math.ceil(uv[:, 1].max())) + 1, H)
    if x1 <= x0 or y1 <= y0:
        raise InputError("ROI from the camera pose: the recognition area is not in the image")
    return x0, y0, x1 - x0, y1 - y0
