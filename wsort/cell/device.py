"""Taking an image from a real camera (an OpenCV index) or a video/image file."""

from __future__ import annotations

import contextlib
import math
from pathlib import Path

import numpy as np

from wsort.camera import Frame, PinholeCamera, _shown, decode_image
from wsort.config import Cell
from wsort.errors import InputError


def capture_device(cell: Cell, source: str) -> Frame:
    """Read one frame from a camera index (``"0"``) or a video/image file through OpenCV.

    The intrinsics are the cell camera's nominal ones scaled to the frame size (calibrate a real camera
    to do better); the camera pose is unknown.
    """
    import os

    import cv2

    src: int | str = int(source) if source.isdigit() else source
    if isinstance(src, str):
        path = Path(src)
        if not path.is_file():
            raise InputError(f"--camera: {_shown(src)} does not exist (give a camera index or a video/image file)")
        try:  # an image file: decoded from its bytes (OpenCV never sees the name)
            image = decode_image(path.read_bytes(), path)
        except InputError as exc:
            if "not a readable image" not in str(exc):
                raise InputError(f"--camera: {exc}") from None
            image = None
        except OSError as exc:
            raise InputError(f"--camera: cannot read {_shown(src)} ({exc.strerror})") from None
        if image is not None:
            return _frame(cell, image, source)
        try:  # a video: OpenCV opens it by name, and crashes on a name that is not UTF-8
            os.fsencode(src).decode("utf-8")
        except UnicodeDecodeError:
            raise InputError(f"--camera: {_shown(src)}: a video file name must be UTF-8; rename the file") from None
    _quiet_opencv(cv2)
    cap = cv2.VideoCapture(src)
    try:
        ok, bgr = cap.read() if cap.isOpened() else (False, None)
    finally:
        cap.release()
    if not ok or bgr is None:
        raise InputError(f"--camera: cannot read a frame from {_shown(source)}")
    return _frame(cell, cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB), source)


def _quiet_opencv(cv2: object) -> None:
    """OpenCV's video back-ends print WARN lines to stderr for a camera they cannot open: silence them (the
    failure is reported as one error line instead)."""
    with contextlib.suppress(AttributeError):  # an OpenCV without the logging module
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)  # type: ignore[attr-defined]


def _frame(cell: Cell, image: np.ndarray, source: str) -> Frame:
    """A frame of an external camera: nominal intrinsics scaled to the image, pose unknown."""
    h, w = image.shape[:2]
    f = (w / 2) / math.tan(math.radians(cell.camera.hfov_deg) / 2)
    K = np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])
    return Frame(image, PinholeCamera(w, h, K), lighting="real", source=f"camera:{_shown(source)}")
