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

from wsort.calibration.file import Calibration, check_valid_for, load_calibration, save_calibration
from wsort.calibration.models import DEFAULT_METHOD, METHODS, PixelToTable, apply_model, fit_model
from wsort.calibration.procedure import (
    HELDOUT_POINTS,
    PUBLISHED_MM,
    CalibrationRun,
    Observation,
    heldout_points,
    run_calibration,
    spread_points,
)

__all__ = [
    "DEFAULT_METHOD",
    "HELDOUT_POINTS",
    "METHODS",
    "PUBLISHED_MM",
    "Calibration",
    "CalibrationRun",
    "Observation",
    "PixelToTable",
    "apply_model",
    "check_valid_for",
    "fit_model",
    "heldout_points",
    "load_calibration",
    "run_calibration",
    "save_calibration",
    "spread_points",
]
