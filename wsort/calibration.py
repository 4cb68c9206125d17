"""Pixel -> table calibration of the wrist camera at the capture pose.

Three models map a detected cube's pixel (u, v) to its table position (x, y) [m]:

* ``regression`` — the course's model: two independent 1-D fits ``x = k1 v + b1``, ``y = k2 u + b2``
  (scikit-learn). Exact only if the image axes are aligned with the table's and the camera looks
  straight down without distortion.
* ``affine`` — a full 2-D affine map, least squares; absorbs a rotated or sheared camera.
* ``homography`` — the plane-to-plane projective map (``cv2.findHomography``). A pinhole camera maps the
  plane of the cubes' top faces to the image by a homography, so this model is exact for any camera pose;
  it is the default.

Pixels are undistorted first when the camera's distortion is known (the capture sidecar records it).
The procedure (:func:`run_calibration`) is the course's: the arm visits N points spread over the
recognition area; at each a red cube is placed right under the gripper; the arm returns to the capture
pose, the cube is detected, and the pair (pixel, tool position from forward kinematics) recorded. Then
the cube is placed at held-out points and each model's error is measured there.
"""

from __future__ import annotations

import datetime as _dt
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wsort.config import Cell, CubePlacement, Node, write_yaml
from wsort.errors import ConfigError, DetectionError, InputError

log = logging.getLogger(__name__)

METHODS = ("homography", "affine", "regression")
DEFAULT_METHOD = "homography"
POINT_INSET = 0.02  # [m] calibration and test points keep this far inside the recognition area's edge
VISIT_HEIGHT = 0.05  # [m] tool height above the table when visiting a calibration point
ATTEMPTS_PER_POINT = 3
HELDOUT_POINTS = 8

# The published sorting work's errors on 8 test points (mean, max) [mm], for comparison.
PUBLISHED_MM = {
    "affine, undistorted camera": (11.7, 19.9),
    "affine, without undistortion": (38.1, 74.0),
    "ARTag markers": (8.4, 18.4),
}


# ----------------------------------------------------------------------------------------------- models


@dataclass(frozen=True)
class PixelToTable:
    """A fitted pixel -> table map.

    Attributes:
        method: One of :data:`METHODS`.
        params: ``regression``: ``[[k1, b1], [k2, b2]]``; ``affine``: 2x3 matrix; ``homography``: 3x3.
        K: Camera intrinsics used to undistort (3, 3), or ``None``.
        dist: Radial distortion (k1, k2) removed before the map is applied.
    """

    method: str
    params: np.ndarray
    K: np.ndarray | None = None
    dist: tuple[float, float] = (0.0, 0.0)

    def undistort(self, uv: np.ndarray) -> np.ndarray:
        uv = np.atleast_2d(np.asarray(uv, dtype=float))
        if self.K is None or not any(self.dist):
            return uv
        from wsort.camera import PinholeCamera

        return PinholeCamera(0, 0, self.K, self.dist).undistort_pixels(uv)

    def pixel_to_table(self, uv: np.ndarray) -> np.ndarray:
        """Table positions (x, y) [m], shape (N, 2), of pixels (u, v), shape (N, 2)."""
        return apply_model(self.method, self.params, self.undistort(uv))


def fit_model(method: str, uv: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """Fit ``method`` to pixel/table pairs, shapes (N, 2) and (N, 2); returns its parameters."""
    uv, xy = np.asarray(uv, dtype=float), np.asarray(xy, dtype=float)
    need = {"regression": 2, "affine": 3, "homography": 4}[method]
    if len(uv) < need:
        raise InputError(f"--points: the {method} method needs at least {need} points, got {len(uv)}")
    if method == "regression":
        from sklearn.linear_model import LinearRegression

        fx = LinearRegression().fit(uv[:, 1:2], xy[:, 0])  # x from the image row v
        fy = LinearRegression().fit(uv[:, 0:1], xy[:, 1])  # y from the image column u
        return np.array([[fx.coef_[0], fx.intercept_], [fy.coef_[0], fy.intercept_]])
    if method == "affine":
        A = np.hstack([uv, np.ones((len(uv), 1))])
        M, *_ = np.linalg.lstsq(A, xy, rcond=None)
        return M.T  # (2, 3)
    if method == "homography":
        import cv2

        # normalise for conditioning; method 0: least squares over all points (no outlier rejection)
        H, _ = cv2.findHomography(uv.reshape(-1, 1, 2), xy.reshape(-1, 1, 2), 0)
        if H is None:
            raise DetectionError("homography fit failed: the calibration points are degenerate (collinear?)")
        return H / H[2, 2]
    raise InputError(f"--method: {method!r} is not one of: {', '.join(METHODS)}")


def apply_model(method: str, params: np.ndarray, uv: np.ndarray) -> np.ndarray:
    uv = np.atleast_2d(np.asarray(uv, dtype=float))
    if method == "regression":
        (k1, b1), (k2, b2) = params
        return np.stack([k1 * uv[:, 1] + b1, k2 * uv[:, 0] + b2], axis=1)
    if method == "affine":
        return uv @ params[:, :2].T + params[:, 2]
    h = np.hstack([uv, np.ones((len(uv), 1))]) @ params.T
    return h[:, :2] / h[:, 2:3]


# ----------------------------------------------------------------------------------------------- file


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

    def pixel_to_table(self, uv: np.ndarray) -> np.ndarray:
        return self.model.pixel_to_table(uv)

    def to_yaml(self) -> dict[str, Any]:
        reg = fit_model("regression", self.model.undistort(self.fit_uv), self.fit_xy)
        err = self.heldout_error_mm
        return {
            "version": 1,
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
                       dict(n.raw("comparison_mm", {}) or {}))


def _matrix(n: Node, key: str, shape: tuple[int, int]) -> np.ndarray:
    value = n.raw(key)
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise n.error(key, f"expected a {shape[0]}x{shape[1]} matrix of numbers") from None
    if arr.shape != shape or not np.all(np.isfinite(arr)):
        raise n.error(key, f"expected a {shape[0]}x{shape[1]} matrix of numbers, got shape {arr.shape}")
    return arr


# ----------------------------------------------------------------------------------------------- procedure


def spread_points(cell: Cell, n: int, inset: float = POINT_INSET) -> np.ndarray:
    """``n`` table points (x, y) [m] spread over the recognition area by farthest-point sampling of a grid.

    The first four are the inset corners, then the centre, then edge midpoints: 5 points give the
    corners and the centre, 9 a 3x3 grid.
    """
    if n < 1:
        raise InputError(f"--points: expected at least 1, got {n}")
    a = cell.recognition_area
    xs = np.linspace(a.x[0] + inset, a.x[1] - inset, 9)
    ys = np.linspace(a.y[0] + inset, a.y[1] - inset, 13)
    grid = np.array([(x, y) for x in xs for y in ys])
    corners = [grid[0], grid[12], grid[-13], grid[-1]]
    chosen = [c for c in corners[: min(n, 4)]]
    d = np.min([np.linalg.norm(grid - c, axis=1) for c in chosen], axis=0)
    while len(chosen) < n:
        # farthest from the chosen ones; ties broken by closeness to the centre, then grid order
        centre = np.array(a.center)
        score = d - 1e-6 * np.linalg.norm(grid - centre, axis=1)
        k = int(np.argmax(score))
        if d[k] <= 1e-9:
            raise InputError(f"--points: {n} points do not fit in the recognition area")
        chosen.append(grid[k])
        d = np.minimum(d, np.linalg.norm(grid - grid[k], axis=1))
    return np.array(chosen[:n])


def heldout_points(cell: Cell, fit: np.ndarray, count: int = HELDOUT_POINTS) -> np.ndarray:
    """Test points (a 2 x count/2 grid at the quarter positions), none within 1 cm of a fitting point."""
    a = cell.recognition_area
    cols = max(1, math.ceil(count / 2))
    xs = np.linspace(a.x[0], a.x[1], 5)[[1, 3]]
    ys = a.y[0] + (np.arange(cols) + 0.5) * (a.y[1] - a.y[0]) / cols
    pts = np.array([(x, y) for x in xs for y in ys])[:count]
    if len(fit):
        keep = np.min(np.linalg.norm(pts[:, None, :] - fit[None, :, :], axis=2), axis=1) > 0.01
        pts = pts[keep]
    return pts


@dataclass(frozen=True)
class Observation:
    xy: np.ndarray  # table position [m]
    uv: np.ndarray  # detected pixel (as seen, distorted) [px]
    attempts: int


@dataclass(frozen=True)
class CalibrationRun:
    """What a calibration run measured: the fitting and held-out observations and every model's errors."""

    calibration: Calibration
    fit: list[Observation]
    heldout: list[Observation]
    errors_mm: dict[str, np.ndarray]  # method -> held-out errors
    undistorted: bool


def run_calibration(cell: Cell, *, points: int = 5, method: str = DEFAULT_METHOD, lighting: str = "neutral",
                    seed: int = 0, distortion: tuple[float, float] = (0.0, 0.0), noise: float = 0.0,
                    vision_path: str | Path | None = None, color: str = "red", undistort: bool = True,
                    holdout: int = HELDOUT_POINTS, prompt: Callable[[str], None] | None = None,
                    progress: Callable[[str], None] | None = None) -> CalibrationRun:
    """Run the automatic calibration in the simulated cell and fit every model.

    Args:
        points: Number of calibration points.
        method: The model saved (all are fitted and compared).
        undistort: Undistort detections with the camera's known intrinsics before fitting.
        prompt: Called before each capture with an instruction for a person (``--interactive``).
        progress: Called with a short status line per step.

    Raises:
        DetectionError: The cube was not seen at a point after :data:`ATTEMPTS_PER_POINT` tries.
    """
    from wsort.motion.kinematics import top_down_pose
    from wsort.resources import calib_path
    from wsort.sim import SimWorld
    from wsort.vision import detect, load_vision

    if method not in METHODS:
        raise InputError(f"--method: {method!r} is not one of: {', '.join(METHODS)}")
    if color not in cell.colors:
        raise InputError(f"--color: {color!r} is not one of: {', '.join(cell.colors)}")
    vcfg = load_vision(vision_path if vision_path is not None else calib_path("vision.yaml"))
    fit_xy = spread_points(cell, points)
    test_xy = heldout_points(cell, fit_xy, holdout)
    rng = np.random.default_rng(seed)
    with SimWorld(cell, lighting, None, seed=seed, distortion=distortion, noise=noise) as world:
        q_capture = world.capture_configuration()
        camera = world.camera

        def observe(xy: np.ndarray, label: str, under_tool: bool) -> Observation:
            if under_tool:  # the arm visits the point; the cube goes right under the gripper
                q_pt = world.kin.ik(top_down_pose(xy[0], xy[1], VISIT_HEIGHT, 0.0), q_capture, target=label)
                world.set_arm(q_pt)
                world.step(2)
                at = world.kin.T_tool_to_base(world.arm_q())[:2, 3]  # where the robot says its tool is
            else:
                at = np.asarray(xy, dtype=float)
            if prompt is not None:
                prompt(f"{label}: place the {color} cube under the gripper at ({at[0]:.3f}, {at[1]:.3f}) m, press Enter")
            cube = world.spawn_cube(CubePlacement(color, float(at[0]), float(at[1]), float(rng.uniform(0, math.pi / 2))))
            world.set_arm(q_capture)
            try:
                for attempt in range(1, ATTEMPTS_PER_POINT + 1):
                    world.step(24)
                    frame = world.capture()
                    found = [d for d in detect(frame.image, vcfg) if d.color == color]
                    if len(found) == 1:
                        if progress:
                            progress(f"{label}: ({at[0]:.3f}, {at[1]:.3f}) m -> pixel ({found[0].u:.2f}, {found[0].v:.2f})")
                        return Observation(at, np.array([found[0].u, found[0].v]), attempt)
                    log.info("%s: attempt %d saw %d %s cubes; retrying", label, attempt, len(found), color)
            finally:
                world.remove_cube(cube)
            raise DetectionError(f"calibration {label}: the {color} cube at ({at[0]:.3f}, {at[1]:.3f}) m was not "
                                 f"detected in {ATTEMPTS_PER_POINT} captures (check calib/vision.yaml and the lighting)")

        fit_obs = [observe(xy, f"point {i + 1}/{len(fit_xy)}", True) for i, xy in enumerate(fit_xy)]
        held_obs = [observe(xy, f"test point {i + 1}/{len(test_xy)}", False) for i, xy in enumerate(test_xy)]
        tool_pos = world.kin.T_tool_to_base(q_capture)[:3, 3]

    K = camera.K if undistort else None
    dist = camera.dist if undistort else (0.0, 0.0)
    uv = np.array([o.uv for o in fit_obs])
    xy = np.array([o.xy for o in fit_obs])
    h_uv = np.array([o.uv for o in held_obs]).reshape(-1, 2)
    h_xy = np.array([o.xy for o in held_obs]).reshape(-1, 2)
    errors: dict[str, np.ndarray] = {}
    models: dict[str, PixelToTable] = {}
    for m in METHODS:
        try:
            shell = PixelToTable(m, np.zeros(0), K, dist)
            models[m] = PixelToTable(m, fit_model(m, shell.undistort(uv), xy), K, dist)
            errors[m] = 1000 * np.linalg.norm(models[m].pixel_to_table(h_uv) - h_xy, axis=1)
        except InputError:
            if m == method:
                raise
    comparison = {m: {"mean": round(float(e.mean()), 4), "max": round(float(e.max()), 4)} for m, e in errors.items()}
    cal = Calibration(models[method], tuple(float(v) for v in q_capture), (float(tool_pos[0]), float(tool_pos[1]),
                      float(tool_pos[2])), uv, xy, h_xy, errors[method],
                      _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), comparison)
    return CalibrationRun(cal, fit_obs, held_obs, errors, undistort)


def check_valid_for(cal: Calibration, q_capture: np.ndarray, path: str | Path = "calibration.yaml",
                    tol: float = 1e-3) -> None:
    """Raise when the arm's capture configuration differs from the one the calibration was made at."""
    if len(cal.capture_q) and np.max(np.abs(np.asarray(cal.capture_q) - q_capture)) > tol:
        raise ConfigError(path, "capture_pose.q", "the calibration was made at another capture pose; run wsort calibrate")
