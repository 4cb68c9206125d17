"""calibration.yaml: a fitted pixel -> table map, the capture pose it holds at, and how well it held out."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wsort.calibration.models import METHODS, PixelToTable, fit_model
from wsort.config import Node, write_yaml
from wsort.errors import ConfigError


@dataclass(frozen=True)
class Calibration:
    """The contents of calibration.yaml."""

    model: PixelToTable
    capture_q: tuple[float, ...]  # arm configuration the map is valid for [rad]
    capture_tool_position: tuple[float, float, float]  # [m]
    fit_uv: np.ndarray  # (N, 2) px
    fit_xy: np.ndarray  # (N, 2) m
    heldout_xy: np.ndarray  # (M, 2) m
    heldout_error_mm: np.ndarray  # (M,) of this model
    date: str = ""
    comparison: dict[str, dict[str, float]] = field(default_factory=dict)
    robot: str | None = None  # the robot it was made with (None: a file from before robots were data)

    def pixel_to_table(self, uv: np.ndarray) -> np.ndarray:
        return self.model.pixel_to_table(uv)

    def to_yaml(self) -> dict[str, Any]:
        reg = fit_model("regression", self.model.undistort(self.fit_uv), self.fit_xy)
        err = self.heldout_error_mm
        return {
            "version": 1,
            "robot": self.robot,
            "method": self.model.method,
            "params": self.model.params.tolist(),  # full precision: the coefficients round-trip exactly
            "camera": {"K": None if self.model.K is None else self.model.K.round(6).tolist(),
                       "distortion": list(self.model.dist)},
            "capture_pose": {"q": [round(v, 9) for v in self.capture_q],
                             "tool_position": [round(v, 6) for v in self.capture_tool_position]},
            # the course's vision_config.yaml form: x = reg_x[0] * v + reg_x[1], y = reg_y[0] * u + reg_y[1]
            "reg_x": [float(reg[0, 0]), float(reg[0, 1])],
            "reg_y": [float(reg[1, 0]), float(reg[1, 1])],
            "fit_points": [{"pixel": [round(float(u), 4), round(float(v), 4)], "table": [round(float(x), 6), round(float(y), 6)]}
                           for (u, v), (x, y) in zip(self.fit_uv, self.fit_xy, strict=True)],
            "heldout": {
                "points": [[round(float(x), 6), round(float(y), 6)] for x, y in self.heldout_xy],
                "error_mm": [round(float(e), 4) for e in err],
                "mean_mm": round(float(err.mean()), 4) if len(err) else None,
                "max_mm": round(float(err.max()), 4) if len(err) else None,
            },
            "comparison_mm": self.comparison,
            "date": self.date,
        }


def save_calibration(cal: Calibration, path: str | Path) -> Path:
    return write_yaml(path, cal.to_yaml(), header="wsort calibrate: pixel -> table map at the capture pose")


def load_calibration(path: str | Path) -> Calibration:
    """Read calibration.yaml.

    Raises:
        ConfigError: Missing file, invalid YAML or a missing/invalid key (named).
    """
    n = Node.load(path)
    unknown = sorted(set(n.keys()) - set(CALIBRATION_KEYS))
    if unknown:
        raise n.error(unknown[0], f"unknown key; expected one of: {', '.join(CALIBRATION_KEYS)}")
    n.version()
    method = n.str("method", choices=METHODS)
    shape = {"regression": (2, 2), "affine": (2, 3), "homography": (3, 3)}[method]
    params = _matrix(n, "params", shape)
    cam = n.node("camera")
    K = _matrix(cam, "K", (3, 3)) if cam.has("K") else None
    dist = cam.vec("distortion", 2, (0.0, 0.0))
    cap = n.node("capture_pose")
    fit = n.nodes("fit_points")
    fit_uv = np.array([f.vec("pixel", 2) for f in fit]) if fit else np.zeros((0, 2))
    fit_xy = np.array([f.vec("table", 2) for f in fit]) if fit else np.zeros((0, 2))
    held = n.node("heldout") if n.has("heldout") else None
    hx = _points(held, "points") if held else np.zeros((0, 2))
    he = np.array(held.vec("error_mm", default=()), dtype=float) if held and held.has("error_mm") else np.zeros(0)
    comparison = n.raw("comparison_mm", {}) or {}
    if not isinstance(comparison, dict):
        raise n.error("comparison_mm", f"expected a mapping of method -> {{mean, max}} [mm], got {comparison!r}"[:120])
    _check_invertible(n, method, params)
    if K is not None and not (K[0, 0] > 0 and K[1, 1] > 0 and np.allclose(K[2], (0.0, 0.0, 1.0))):
        raise cam.error("K", "expected camera intrinsics [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0")
    model = PixelToTable(method, params, K, (dist[0], dist[1]))
    _check_finite_over_image(n, model, fit_uv)
    tp = cap.vec("tool_position", 3)
    return Calibration(model, cap.vec("q"), (tp[0], tp[1], tp[2]), fit_uv, fit_xy, hx, he, n.str("date", ""),
                       dict(comparison), n.str("robot") if n.has("robot") else None)


CALIBRATION_KEYS = ("version", "robot", "method", "params", "camera", "capture_pose", "reg_x", "reg_y", "fit_points",
                    "heldout", "comparison_mm", "date")
SINGULAR_RATIO = 1e-10  # smallest / largest singular value below which a map is singular (pixels collapse to a line)
MIN_DENOMINATOR = 1e-9  # a homography's w = h3 . (u, v, 1) this close to 0 sends a pixel to infinity


def _check_invertible(n: Node, method: str, params: np.ndarray) -> None:
    """Refuse a map that sends the image onto a line or a point (a zero or singular matrix, a zero slope)."""
    if method == "regression":
        if not (abs(params[0, 0]) > 0 and abs(params[1, 0]) > 0):
            raise n.error("params", "a regression slope k1 or k2 is 0: every pixel would map to one line")
        return
    m = params[:, :2] if method == "affine" else params
    s = np.linalg.svd(m, compute_uv=False)
    if not s[0] > 0 or s[-1] <= SINGULAR_RATIO * s[0]:
        raise n.error("params", f"the {method} matrix is singular (or zero): the image would collapse onto a line; "
                      "run wsort calibrate")


def _check_finite_over_image(n: Node, model: PixelToTable, fit_uv: np.ndarray) -> None:
    """A homography must map the whole image (its corners, from K, and the fitted pixels) to finite points on
    one side of its horizon."""
    if model.method != "homography":
        return
    pts = [fit_uv.reshape(-1, 2)]
    if model.K is not None:
        w, h = 2 * model.K[0, 2], 2 * model.K[1, 2]
        pts.append(np.array([[0, 0], [w, 0], [0, h], [w, h], [w / 2, h / 2]]))
    uv = np.vstack(pts)
    if not len(uv):
        return
    den = np.hstack([uv, np.ones((len(uv), 1))]) @ model.params[2]
    if not (np.all(den > MIN_DENOMINATOR) or np.all(den < -MIN_DENOMINATOR)):
        raise n.error("params", "the homography sends part of the image to infinity (its horizon crosses the "
                      "image); run wsort calibrate")


def _points(n: Node, key: str) -> np.ndarray:
    """A list of [x, y] pairs of finite numbers, shape (N, 2)."""
    value = n.raw(key, [])
    ok = isinstance(value, list) and all(
        isinstance(pt, list) and len(pt) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in pt) for pt in value)
    if not ok:
        raise n.error(key, "expected a list of [x, y] pairs of numbers [m]")
    return np.array(value, dtype=float).reshape(-1, 2)


def _matrix(n: Node, key: str, shape: tuple[int, int]) -> np.ndarray:
    value = n.raw(key)
    if not (isinstance(value, list) and all(isinstance(row, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in row) for row in value)):
        raise n.error(key, f"expected a {shape[0]}x{shape[1]} matrix of numbers")
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise n.error(key, f"expected a {shape[0]}x{shape[1]} matrix of numbers") from None
    if arr.shape != shape or not np.all(np.isfinite(arr)):
        raise n.error(key, f"expected a {shape[0]}x{shape[1]} matrix of numbers, got shape {arr.shape}")
    return arr


def check_valid_for(cal: Calibration, q_capture: np.ndarray, path: str | Path = "calibration.yaml",
                    tol: float = 1e-3, robot: str | None = None) -> None:
    """Raise when the calibration was made with another robot, or at another capture configuration."""
    if robot is not None and cal.robot is not None and cal.robot != robot:
        raise ConfigError(path, "robot", f"the calibration was made with the {cal.robot}, not the {robot}; run "
                          f"wsort calibrate --robot {robot}")
    if len(cal.capture_q) != len(q_capture) or (
            len(cal.capture_q) and np.max(np.abs(np.asarray(cal.capture_q) - q_capture)) > tol):
        raise ConfigError(path, "capture_pose.q", "the calibration was made at another capture pose; run wsort calibrate"
                          + (f" --robot {robot}" if robot else ""))
