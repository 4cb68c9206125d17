"""Pixel -> table models: the course's regression, a 2-D affine map, and the plane-to-plane homography.

* ``regression`` — the course's model: two independent 1-D fits ``x = k1 v + b1``, ``y = k2 u + b2``
  (scikit-learn). Exact only if the image axes are aligned with the table's and the camera looks
  straight down without distortion.
* ``affine`` — a full 2-D affine map, least squares; absorbs a rotated or sheared camera.
* ``homography`` — the plane-to-plane projective map (``cv2.findHomography``). A pinhole camera maps the
  plane of the cubes' top faces to the image by a homography, so this model is exact for any camera pose;
  it is the default.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wsort.errors import DetectionError, InputError

METHODS = ("homography", "affine", "regression")
DEFAULT_METHOD = "homography"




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


