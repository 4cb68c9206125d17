"""A calibration carried to another viewing pose through the arm's kinematics.

A homography calibration ``H_cap`` maps pixels to the plane of the cubes' top faces (``z = z_p``) as seen
from the capture pose. A pinhole camera with intrinsics ``K`` at pose ``T`` (camera -> base) maps a point
``(x, y, z_p)`` of that plane to the pixel ``~ K M(T) (x, y, 1)``, with ``M(T) = [r1 r2 (z_p r3 + t)]`` and
``[R | t]`` the base -> camera transform. So ``H_cap ~ (K M_cap)^-1``, hence ``K^-1 ~ M_cap H_cap``, and at a
viewing pose ``T_view``::

    H_view ~ (K M_view)^-1 = M_view^-1 M_cap H_cap

``K`` cancels: only the camera's motion between the two poses enters, and that comes from forward
kinematics (the wrist camera's mount is part of the robot's model). An error of the mount that both poses
share cancels to first order; the calibration's own error carries over unchanged. Lens distortion is a
property of the pixel, not the pose: the transferred map undistorts as the original does.

Only the homography is exact for a pinhole camera at any pose; the regression and affine models cannot be
carried (:func:`transfer_model` raises), and the loop then keeps to the capture pose.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wsort.calibration.models import PixelToTable
from wsort.errors import InputError


def plane_matrix(T_camera_to_base: np.ndarray, plane_z: float) -> np.ndarray:
    """``M = [r1 r2 (z_p r3 + t)]`` of the base -> camera transform: table plane (x, y, 1) -> camera ray, (3, 3)."""
    T = np.linalg.inv(np.asarray(T_camera_to_base, dtype=float))  # base -> camera
    R, t = T[:3, :3], T[:3, 3]
    return np.column_stack([R[:, 0], R[:, 1], plane_z * R[:, 2] + t])


def transfer_model(model: PixelToTable, T_camera_to_base_capture: np.ndarray, T_camera_to_base_view: np.ndarray,
                   plane_z: float) -> PixelToTable:
    """``model`` (valid at the capture pose) as the pixel -> table map of the camera at ``T_camera_to_base_view``.

    Args:
        model: A ``homography`` calibration fitted at the plane ``z = plane_z`` [m].
        T_camera_to_base_capture: The camera's pose [m] where the calibration holds (its forward kinematics).
        T_camera_to_base_view: The camera's pose [m] at the viewing configuration.
        plane_z: Height [m] of the calibration plane (the cubes' top faces).

    Raises:
        InputError: The model is not a homography.
    """
    if model.method != "homography":
        raise InputError(f"a {model.method} calibration holds at its capture pose only; "
                         "another viewing pose needs a homography (wsort calibrate --method homography)")
    H = np.linalg.inv(plane_matrix(T_camera_to_base_view, plane_z)) @ plane_matrix(T_camera_to_base_capture, plane_z) \
        @ np.asarray(model.params, dtype=float)
    return dataclasses.replace(model, params=H / H[2, 2])


def table_to_pixel(model: PixelToTable, xy: np.ndarray) -> np.ndarray:
    """The undistorted pixels (u, v) of table points (x, y) [m] on the calibration plane, (N, 2) -> (N, 2)
    (the inverse of a homography model, before distortion: where the points appear up to the lens's bend)."""
    if model.method != "homography":
        raise InputError(f"table_to_pixel: needs a homography model, got {model.method}")
    p = np.column_stack([np.atleast_2d(xy), np.ones(len(np.atleast_2d(xy)))]) @ np.linalg.inv(model.params).T
    return np.asarray(p[:, :2] / p[:, 2:3])
