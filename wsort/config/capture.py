"""The sidecar of a captured image (``<stem>.yaml`` beside ``<stem>.png``): how the image was taken.

Written by :meth:`wsort.camera.Frame.save`, read by :func:`wsort.camera.load_frame`.
"""

from __future__ import annotations

from wsort.config.fields import (
    Integer,
    Matrix3x3,
    Matrix4x4,
    Name,
    Number,
    PositiveInteger,
    Text,
    Vector,
    Vector2,
    Vector3,
    Version1,
)
from wsort.config.validate import FileModel

SIDECAR_FILE_VERSION = 1


class TruthEntry(FileModel):
    """One cube's ground truth (simulation only, for testing): colour, centre ``position`` [m] in the base
    frame, ``yaw_deg`` [deg]."""

    color: Name
    position: Vector3
    yaw_deg: Number = 0.0


class CaptureSidecar(FileModel):
    """The contents of a capture sidecar (version 1).

    ``size`` is (width, height) [px]; ``K`` the intrinsics [px] (OpenCV convention, integer coordinates at
    pixel centres); ``distortion`` the radial (k1, k2); ``T_camera_to_base`` the optical frame (z forward, x
    right, y down) and ``T_tool_to_base`` the tool, both 4x4 with translations [m]; ``q`` the arm [rad].
    """

    version: Version1 = SIDECAR_FILE_VERSION
    image: Text | None = None
    source: Text = "file"
    size: tuple[PositiveInteger, PositiveInteger] | None = None
    K: Matrix3x3
    distortion: Vector2 = (0.0, 0.0)
    lighting: Text = "real"
    scenario: Text | None = None
    seed: Integer | None = None
    T_camera_to_base: Matrix4x4 | None = None
    T_tool_to_base: Matrix4x4 | None = None
    q: Vector | None = None
    ground_truth: tuple[TruthEntry, ...] = ()


__all__ = ["CaptureSidecar", "TruthEntry"]
