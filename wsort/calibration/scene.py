"""The fixed scene camera's calibration to the robot (eye-to-hand), made by the arm itself.

The arm carries a marker (a cyan ball held at the tool, :mod:`wsort.sim.marker` in simulation) to known
points: a grid over the table at two heights. Where the marker is, the arm says from its own joint readings
(forward kinematics of the measured configuration, the marker's offset in the tool frame); where it appears,
the scene camera says (the ball's centroid). With the camera's intrinsics from the cell data, OpenCV's
``solvePnP`` (iterative, then Levenberg-Marquardt refinement) fits the camera's pose in the cell frame,
``T_camera_to_cell``. A pixel then maps to a table position on any horizontal plane ``z`` by intersecting its
ray with the plane: the top faces of the objects lie at ``z = edge``.

The error is measured on held-out points near the table, which the fit never saw (mean/max [mm]), reported
beside the published figures (:data:`wsort.calibration.procedure.PUBLISHED_MM`).

scene-calibration.yaml (version 1)::

    version: 1
    robot: wx250s
    camera: {K: [[...], [...], [0, 0, 1]], distortion: [0, 0], size: [640, 480]}
    T_camera_to_cell: [[...4 x 4...]]
    fit_points: [{point: [x, y, z], pixel: [u, v]}, ...]
    heldout: {points: [[x, y, z], ...], error_mm: [...], mean_mm: 0.4, max_mm: 0.9}   # the marker, held out
    heldout_cubes: {points: [[x, y], ...], error_mm: [...], mean_mm: 0.3, max_mm: 0.6}  # cubes, detected
    date: "2026-12-19T19:30:00+00:00"
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from wsort.config import write_yaml
from wsort.config.fields import Matrix3x3, Matrix4x4, Name, Text, Vector, Vector2, Vector3, Version1
from wsort.config.validate import FileModel, load_model
from wsort.errors import ConfigError, DetectionError

MARKER_HSV_LOW = (85, 120, 60)  # OpenCV HSV (H 0-180): the cyan marker, hue 170-200 deg
MARKER_HSV_HIGH = (100, 255, 255)
MIN_MARKER_PX = 6  # [px] fewer marker pixels: not seen (hidden behind a link)
MIN_MARKER_ROUNDNESS = 0.75  # marker pixels / its enclosing disc's: below, part of the ball is hidden
FIT_HEIGHTS = (0.03, 0.10)  # [m] the marker's centre above the table at the fitting points
HELDOUT_HEIGHT = 0.02  # [m] ... at the held-out points: the objects' top faces
GRID_X = (0.0, 0.14, 0.28, 0.42)  # [m] fitting grid over the table the camera sees
GRID_Y = (-0.24, -0.08, 0.08, 0.24)  # [m]


@dataclass(frozen=True)
class SceneCalibration:
    """The scene camera's pose in the cell frame, fitted by the arm, and how well it held out.

    Attributes:
        K: Intrinsics [px], shape (3, 3).
        dist: Radial distortion (k1, k2).
        size: Image (width, height) [px].
        T_camera_to_cell: Optical frame (z forward, x right, y down) in the cell frame [m], shape (4, 4).
        fit_points: Marker centres [m], shape (N, 3), and their pixels ``fit_uv`` [px], shape (N, 2).
        heldout_points: Held-out marker centres [m], shape (M, 3), and their errors [mm], shape (M,).
        cube_points: Cubes put at held-out table points [m], (K, 2), and their detected positions' errors [mm].
        robot: The robot whose arm made it.
    """

    K: np.ndarray
    dist: tuple[float, float]
    size: tuple[int, int]
    T_camera_to_cell: np.ndarray
    fit_points: np.ndarray
    fit_uv: np.ndarray
    heldout_points: np.ndarray
    heldout_error_mm: np.ndarray
    robot: str
    date: str = ""
    cube_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # [m] (M, 2) held-out cubes
    cube_error_mm: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (M,) their detected positions' errors

    def pixel_to_plane(self, uv: np.ndarray, z: float) -> np.ndarray:
        """Cell positions (x, y) [m], shape (N, 2), where the rays of pixels ``uv`` (N, 2) meet the plane ``z`` [m]."""
        import cv2

        uv = np.atleast_2d(np.asarray(uv, dtype=float)).reshape(-1, 1, 2)
        dist = np.array([self.dist[0], self.dist[1], 0.0, 0.0, 0.0])
        xn = cv2.undistortPoints(uv, self.K, dist).reshape(-1, 2)  # normalised image coordinates
        rays_cam = np.hstack([xn, np.ones((len(xn), 1))])
        R, eye = self.T_camera_to_cell[:3, :3], self.T_camera_to_cell[:3, 3]
        rays = rays_cam @ R.T
        t = (z - eye[2]) / rays[:, 2]
        return (eye[None, :] + t[:, None] * rays)[:, :2]

    def to_table(self, z: float) -> Callable[[np.ndarray], np.ndarray]:
        """A pixel -> table map on the plane ``z`` [m] (what :func:`wsort.vision.detect` takes)."""
        return lambda uv: self.pixel_to_plane(uv, z)

    def to_yaml(self) -> dict[str, Any]:
        err = self.heldout_error_mm
        return {
            "version": 1, "robot": self.robot,
            "camera": {"K": self.K.round(6).tolist(), "distortion": list(self.dist), "size": list(self.size)},
            "T_camera_to_cell": self.T_camera_to_cell.tolist(),
            "fit_points": [{"point": [round(float(v), 6) for v in pt], "pixel": [round(float(v), 4) for v in uv]}
                           for pt, uv in zip(self.fit_points, self.fit_uv, strict=True)],
            "heldout": {"points": [[round(float(v), 6) for v in pt] for pt in self.heldout_points],
                        "error_mm": [round(float(e), 4) for e in err],
                        "mean_mm": round(float(err.mean()), 4) if len(err) else None,
                        "max_mm": round(float(err.max()), 4) if len(err) else None},
            "heldout_cubes": {"points": [[round(float(v), 6) for v in pt] for pt in self.cube_points],
                              "error_mm": [round(float(e), 4) for e in self.cube_error_mm],
                              "mean_mm": round(float(self.cube_error_mm.mean()), 4) if len(self.cube_error_mm) else None,
                              "max_mm": round(float(self.cube_error_mm.max()), 4) if len(self.cube_error_mm) else None},
            "date": self.date,
        }


class _Camera(FileModel):
    K: Matrix3x3
    distortion: Vector2 = (0.0, 0.0)
    size: tuple[int, int]


class _FitPoint(FileModel):
    point: Vector3
    pixel: Vector2


class _HeldoutCubes(FileModel):
    points: list[Vector2] = Field(default_factory=list)
    error_mm: Vector = ()
    mean_mm: float | None = None
    max_mm: float | None = None


class _Heldout(FileModel):
    points: list[Vector3] = Field(default_factory=list)
    error_mm: Vector = ()
    mean_mm: float | None = None
    max_mm: float | None = None


class SceneCalibrationFile(FileModel):
    """The model of scene-calibration.yaml (see the module's docstring)."""

    version: Version1
    robot: Name
    camera: _Camera
    T_camera_to_cell: Matrix4x4
    fit_points: list[_FitPoint] = Field(default_factory=list)
    heldout: _Heldout = Field(default_factory=_Heldout)
    heldout_cubes: _HeldoutCubes = Field(default_factory=_HeldoutCubes)
    date: Text = ""


def save_scene_calibration(cal: SceneCalibration, path: str | Path) -> Path:
    """Write atomically; loads back with :func:`load_scene_calibration`."""
    return write_yaml(path, cal.to_yaml(), header="wsort calibrate --camera scene: the fixed scene camera's pose "
                      "in the cell frame, fitted by the arm")


def load_scene_calibration(path: str | Path, robot: str | None = None) -> SceneCalibration:
    """Read scene-calibration.yaml.

    Raises:
        ConfigError: Missing, invalid (file and key named), not a rigid pose, or made with another robot.
    """
    f = load_model(path, SceneCalibrationFile)
    T = np.array(f.T_camera_to_cell, dtype=float)
    R = T[:3, :3]
    if not (np.allclose(R @ R.T, np.eye(3), atol=1e-6) and abs(np.linalg.det(R) - 1) < 1e-6
            and np.allclose(T[3], (0, 0, 0, 1))):
        raise ConfigError(path, "T_camera_to_cell", "not a rigid transform (rotation and translation)")
    if robot is not None and f.robot != robot:
        raise ConfigError(path, "robot", f"made with the {f.robot}, not the {robot}; run wsort calibrate --camera "
                          f"scene --robot {robot}")
    K = np.array(f.camera.K, dtype=float)
    fit = f.fit_points
    return SceneCalibration(K, (f.camera.distortion[0], f.camera.distortion[1]), (f.camera.size[0], f.camera.size[1]),
                            T, np.array([x.point for x in fit]).reshape(-1, 3), np.array([x.pixel for x in fit]).reshape(-1, 2),
                            np.array(f.heldout.points, dtype=float).reshape(-1, 3),
                            np.array(f.heldout.error_mm, dtype=float), f.robot, f.date,
                            np.array(f.heldout_cubes.points, dtype=float).reshape(-1, 2),
                            np.array(f.heldout_cubes.error_mm, dtype=float))


def find_marker(image: np.ndarray) -> tuple[float, float] | None:
    """The marker ball's centroid (u, v) [px] in an RGB image, or ``None`` when too little of it is seen."""
    import cv2

    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    mask = cv2.inRange(hsv, np.array(MARKER_HSV_LOW), np.array(MARKER_HSV_HIGH))
    n, labels, stats, cents = cv2.connectedComponentsWithStats(mask)
    if n <= 1:
        return None
    k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    area = float(stats[k, cv2.CC_STAT_AREA])
    if area < MIN_MARKER_PX:
        return None
    pts = np.argwhere(labels == k)[:, ::-1].astype(np.float32)
    _, r = cv2.minEnclosingCircle(pts)
    if area < MIN_MARKER_ROUNDNESS * np.pi * (r + 0.5) ** 2:  # a ball cut by a link in front of it: biased
        return None
    return float(cents[k][0]), float(cents[k][1])


def fit_camera_pose(points: np.ndarray, uv: np.ndarray, K: np.ndarray, dist: tuple[float, float]) -> np.ndarray:
    """T_camera_to_cell [m], shape (4, 4), from marker centres (N, 3) [m] and their pixels (N, 2) (solvePnP).

    Raises:
        DetectionError: Fewer than 6 points, or the fit failed.
    """
    import cv2

    if len(points) < 6:
        raise DetectionError(f"scene camera calibration: {len(points)} marker points seen; at least 6 are needed")
    d = np.array([dist[0], dist[1], 0.0, 0.0, 0.0])
    obj, img = np.asarray(points, dtype=np.float64), np.asarray(uv, dtype=np.float64)
    ok, rvec, tvec = cv2.solvePnP(obj, img, K, d, flags=cv2.SOLVEPNP_ITERATIVE)
    if not ok:
        raise DetectionError("scene camera calibration: solvePnP found no pose")
    rvec, tvec = cv2.solvePnPRefineLM(obj, img, K, d, rvec, tvec)
    R, _ = cv2.Rodrigues(rvec)
    T_cell_to_camera = np.eye(4)
    T_cell_to_camera[:3, :3], T_cell_to_camera[:3, 3] = R, tvec.ravel()
    return np.linalg.inv(T_cell_to_camera)


def now_iso() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


__all__ = ["SceneCalibration", "SceneCalibrationFile", "find_marker", "fit_camera_pose", "load_scene_calibration",
           "save_scene_calibration"]
