"""The expected size of a cube's top face in the image, from the geometry instead of from blobs.

A top face is a square of the cube's edge ``e`` (``data/cell.yaml``) at height ``e`` over the table.
With the camera's pose and intrinsics (a capture sidecar), its four corners are projected (with the lens
distortion) and the polygon's area is the expected area. With only a pixel -> table map (a calibration
fitted on top faces), the area is ``e^2 / |det J|``, ``J`` the map's Jacobian d(x, y)/d(u, v) at the
pixel: any of the calibration models (regression, affine, homography) gives it.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from wsort.camera import PinholeCamera
from wsort.config import Cell

JACOBIAN_STEP_PX = 2.0  # central differences of the pixel -> table map [px]


def polygon_area(uv: np.ndarray) -> float:
    """Area [px] of a polygon, vertices (N, 2) in order (shoelace formula)."""
    u, v = uv[:, 0], uv[:, 1]
    return float(abs(np.dot(u, np.roll(v, -1)) - np.dot(v, np.roll(u, -1))) / 2)


def cube_area_from_pose(camera: PinholeCamera, T_camera_to_base: np.ndarray, cell: Cell,
                        xy: tuple[float, float] | None = None) -> float:
    """Expected top-face area [px] of a cube at table position ``xy`` [m] (default: the recognition area's centre).

    Args:
        camera: Intrinsics (and distortion) of the image.
        T_camera_to_base: Pose of the optical frame in the base frame, shape (4, 4).
        cell: The cell (cube edge, recognition area).
        xy: Where the cube stands [m].
    """
    e = cell.cube.edge
    x, y = cell.recognition_area.center if xy is None else xy
    corners = np.array([(x + a, y + b, e) for a, b in ((e / 2, e / 2), (-e / 2, e / 2), (-e / 2, -e / 2), (e / 2, -e / 2))])
    return polygon_area(camera.project(corners, T_camera_to_base, distort=True))


def cube_area_from_map(pixel_to_table: Callable[[np.ndarray], np.ndarray], uv: tuple[float, float],
                       edge: float) -> float:
    """Expected top-face area [px] at pixel ``uv`` from a pixel -> table map (N, 2) -> (N, 2) [m] and the edge [m]."""
    h = JACOBIAN_STEP_PX
    u, v = uv
    pts = np.array([[u + h, v], [u - h, v], [u, v + h], [u, v - h]], dtype=float)
    xy = np.asarray(pixel_to_table(pts), dtype=float).reshape(4, 2)
    J = np.column_stack([(xy[0] - xy[1]) / (2 * h), (xy[2] - xy[3]) / (2 * h)])
    det = abs(float(np.linalg.det(J)))
    if det <= 0.0:
        from wsort.errors import InputError

        raise InputError("the pixel-to-table map is degenerate at the ROI centre: no cube size from it")
    return edge * edge / det
