"""The camera's pose recovered from the calibration's homography, for objects off the calibration plane.

The calibration fits ``H``: pixel -> table at the plane of the calibration cubes' top faces, ``z = z_p``. With
the intrinsics ``K`` a pinhole camera maps a point (x, y, z_p) of that plane to the pixel
``s (u, v, 1) = K (x r1 + y r2 + (z_p r3 + t))``, so ``K^-1 H^-1 = lambda [r1 r2 (z_p r3 + t)]``: the
first two columns, scaled to unit length (``lambda``) and made orthonormal (SVD), give the rotation with
``r3 = r1 x r2``, the third column then ``t``. The camera centre is ``C = -R^T t`` and a pixel's ray
``C + s R^T K^-1 (u, v, 1)``: a point of the ray at any height, e.g. a ball's centre.

A sphere of radius ``R`` whose centre ``P`` is at distance ``D`` from ``C`` is seen as the cone of half angle
``asin(R / D)``; its image is a near-circle whose mean radius :meth:`CameraPose.sphere_radius_px` computes by
projecting the tangent circle. Inverting that along the centre pixel's ray gives the centre's height from the
apparent radius (:meth:`CameraPose.sphere_height`): the largest apparent radius is the highest ball.

Only the calibration (homography, intrinsics, the calibration plane) is used: no simulator pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wsort.calibration.models import PixelToTable
from wsort.errors import DetectionError

TANGENT_POINTS = 24  # points of a sphere's tangent circle projected to find its apparent radius
HEIGHT_ITERATIONS = 48  # bisection steps of the height search (the bracket shrinks below a micrometre)


@dataclass(frozen=True)
class CameraPose:
    """A pinhole camera over the table.

    Attributes:
        K: Intrinsics, shape (3, 3).
        R_base_to_camera: Rotation taking base-frame vectors into the optical frame, shape (3, 3).
        C_base: Camera centre in the base frame [m], shape (3,).
        model: The pixel map (for its undistortion of pixels).
    """

    K: np.ndarray
    R_base_to_camera: np.ndarray
    C_base: np.ndarray
    model: PixelToTable

    @staticmethod
    def from_homography(model: PixelToTable, plane_z: float) -> CameraPose:
        """The pose from a ``homography`` model fitted at the plane ``z = plane_z`` [m] and its ``K``.

        Raises:
            DetectionError: The model is not a homography with intrinsics.
        """
        if model.method != "homography" or model.K is None:
            raise DetectionError("heights from apparent sizes need a homography calibration with camera "
                                 "intrinsics (wsort calibrate --method homography)")
        K = np.asarray(model.K, dtype=float)
        G = np.linalg.inv(K) @ np.linalg.inv(model.params)  # lambda [r1 r2 (z_p r3 + t)]
        lam = 2.0 / (np.linalg.norm(G[:, 0]) + np.linalg.norm(G[:, 1]))
        if G[2, 2] * lam < 0:  # the plane is in front of the camera: positive depth
            lam = -lam
        r1, r2, col3 = lam * G[:, 0], lam * G[:, 1], lam * G[:, 2]
        U, _, Vt = np.linalg.svd(np.column_stack([r1, r2, np.cross(r1, r2)]))
        R = U @ Vt
        if np.linalg.det(R) < 0:
            R = U @ np.diag([1.0, 1.0, -1.0]) @ Vt
        t = col3 - plane_z * R[:, 2]
        return CameraPose(K, R, -R.T @ t, model)

    def rays(self, uv: np.ndarray) -> np.ndarray:
        """Unit ray directions in the base frame of pixels (u, v), shape (N, 2) -> (N, 3)."""
        uv = self.model.undistort(np.atleast_2d(np.asarray(uv, dtype=float)))
        h = np.column_stack([uv, np.ones(len(uv))]) @ np.linalg.inv(self.K).T
        d = h @ self.R_base_to_camera  # R^T applied to each row
        return np.asarray(d / np.linalg.norm(d, axis=1, keepdims=True))

    def at_height(self, uv: np.ndarray, z: float | np.ndarray) -> np.ndarray:
        """The points (x, y, z) [m] of the pixels' rays at height ``z`` [m], shape (N, 3)."""
        d = self.rays(uv)
        s = (np.asarray(z, dtype=float) - self.C_base[2]) / d[:, 2]
        return np.asarray(self.C_base + s[:, None] * d)

    def project(self, P_base: np.ndarray) -> np.ndarray:
        """Pixels (u, v) of base-frame points (N, 3), undistorted, shape (N, 2)."""
        pc = (np.atleast_2d(P_base) - self.C_base) @ self.R_base_to_camera.T
        h = pc @ self.K.T
        return np.asarray(h[:, :2] / h[:, 2:3])

    def sphere_radius_px(self, P_base: np.ndarray, radius: float) -> float:
        """The mean apparent radius [px] of a sphere of ``radius`` [m] centred at ``P_base`` (3,)."""
        v = np.asarray(P_base, dtype=float) - self.C_base
        D = float(np.linalg.norm(v))
        if radius >= D:
            return math.inf
        axis = v / D
        ref = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = np.cross(axis, ref)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(axis, e1)
        rho = radius * math.sqrt(1.0 - (radius / D) ** 2)  # the tangent circle's radius
        Q = self.C_base + axis * (D - radius**2 / D)  # and its centre
        a = np.arange(TANGENT_POINTS) * (2 * math.pi / TANGENT_POINTS)
        ring = Q + rho * (np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * e2)
        px = self.project(ring)
        return float(np.mean(np.linalg.norm(px - px.mean(axis=0), axis=1)))

    def sphere_height(self, uv: tuple[float, float], radius_px: float, radius: float,
                      z_range: tuple[float, float] = (-0.05, 1.0)) -> float:
        """The height [m] of the centre of a sphere of ``radius`` [m] seen centred at pixel ``uv`` with the
        apparent radius ``radius_px`` [px] (bisection along the pixel's ray; nearer is larger)."""
        lo, hi = z_range[0], min(z_range[1], float(self.C_base[2]) - 2 * radius)
        for _ in range(HEIGHT_ITERATIONS):
            mid = (lo + hi) / 2
            r = self.sphere_radius_px(self.at_height(np.array([uv]), mid)[0], radius)
            if r < radius_px:
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2

    def resting_sphere_radius(self, uv: tuple[float, float], radius_px: float) -> float:
        """The radius [m] of a sphere resting on the table (centre at its radius) seen with ``radius_px`` [px]."""
        lo, hi = 1e-4, 0.5
        for _ in range(HEIGHT_ITERATIONS):
            mid = (lo + hi) / 2
            r = self.sphere_radius_px(self.at_height(np.array([uv]), mid)[0], mid)
            if r < radius_px:
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2

    def face_depth(self, uv: tuple[float, float], edge_px: float, edge: float) -> float:
        """The height [m] of a horizontal square face of ``edge`` [m] seen with ``edge_px`` [px] at ``uv``:
        the depth along the pixel's ray where ``edge`` spans ``edge_px`` (pinhole: depth = f edge / edge_px)."""
        f = float(self.K[0, 0] + self.K[1, 1]) / 2
        d = self.rays(np.array([uv]))[0]
        optical = self.R_base_to_camera[2]  # the optical axis in the base frame
        depth = f * edge / max(edge_px, 1e-9)  # along the optical axis
        s = depth / float(np.dot(d, optical))
        return float(self.C_base[2] + s * d[2])


__all__ = ["CameraPose"]
