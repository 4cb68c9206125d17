"""Taking an image from a real camera (an OpenCV index) or a video/image file."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from wsort.camera import Frame, PinholeCamera
from wsort.config import Cell
from wsort.errors import InputError


def capture_device(cell: Cell, source: str) -> Frame:
    """Read one frame from a camera index (``"0"``) or a video/image file through OpenCV.

    The intrinsics are the cell camera's nominal ones scaled to the frame size (calibrate a real camera
    to do better); the camera pose is unknown.
    """
    import cv2

    src: int | str = int(source) if source.isdigit() else source
    if isinstance(src, str) and not Path(src).exists():
        raise InputError(f"--camera: {src} does not exist (give a camera index or a video file)")
    cap = cv2.VideoCapture(src)
    try:
        ok, bgr = cap.read() if cap.isOpened() else (False, None)
    finally:
        cap.release()
    if not ok or bgr is None:
        raise InputError(f"--camera: cannot read a frame from {source}")
    image = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    h, w = image.shape[:2]
    f = (w / 2) / math.tan(math.radians(cell.camera.hfov_deg) / 2)
    K = np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])
    return Frame(image, PinholeCamera(w, h, K), lighting="real", source=f"camera:{source}")
