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
    hx = np.array(held.raw("points", []), dtype=float).reshape(-1, 2) if held else np.zeros((0, 2))
    he = np.array(held.raw("error_mm", []), dtype=float) if held else np.zeros(0)
    model = PixelToTable(method, params, K, (dist[0], dist[1]))
    tp = cap.vec("tool_position", 3)
    return Calibration(model, cap.vec("q"), (tp[0], tp[1], tp[2]), fit_uv, fit_xy, hx, he, n.str("date", ""),
                       dict(n.raw("comparison_mm", {}) or {}), n.str("robot") if n.has("robot") else None)


def _matrix(n: Node, key: str, shape: tuple[int, int]) -> np.ndarray:
    value = n.raw(key)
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
