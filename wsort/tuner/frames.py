"""Where the tuner's image comes from: a still (an image file, a simulated capture) or a live camera.

A source hands out its newest frame with a sequence number, so the page knows when to redraw: a still
is frame 0 forever; a camera's reader thread numbers every frame it grabs. A video or image file given
to ``--camera`` (as ``wsort capture --camera`` accepts) plays in a loop at :data:`FILE_FPS`, which is how
the live path is exercised without a camera.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from wsort.camera import Frame
from wsort.errors import InputError

__all__ = ["CameraSource", "FrameSource", "Snapshot", "StillSource"]

log = logging.getLogger(__name__)

FILE_FPS = 10.0  # playback rate of a video/image file given to --camera [frames/s]
CAMERA_RETRY_S = 0.1  # wait after a failed grab from a camera device before the next try [s]
STOP_TIMEOUT_S = 2.0  # longest wait for the reader thread to end on close [s]
NOMINAL_HFOV_DEG = 60.0  # horizontal field of view assumed for a camera of unknown intrinsics [deg]


@dataclass(frozen=True)
class Snapshot:
    """One frame of a source.

    Attributes:
        seq: Sequence number, increasing with every new frame (0 for a still).
        image: RGB image, shape (H, W, 3), uint8 (never written to).
    """

    seq: int
    image: np.ndarray


class FrameSource(Protocol):
    """What the tuner needs of an image source."""

    description: str
    live: bool
    frame: Frame  # the first frame, with what is known of the camera (sidecar, pose)

    def latest(self) -> Snapshot:
        """The newest frame."""
        ...

    def close(self) -> None:
        """Stop reading (idempotent)."""
        ...


class StillSource:
    """One image that never changes: a file (with its sidecar, if any) or a simulated capture."""

    live = False

    def __init__(self, frame: Frame, description: str) -> None:
        self.frame = frame
        self.description = description
        image = np.ascontiguousarray(frame.image)
        image.setflags(write=False)
        self._snap = Snapshot(0, image)

    def latest(self) -> Snapshot:
        return self._snap

    def close(self) -> None:
        return None


class CameraSource:
    """A camera index (``"0"``) or a video/image file read by a background thread, newest frame kept.

    The first frame is read in the constructor, so a source that gives nothing fails at once with one line.

    Raises:
        InputError: The file does not exist or no frame can be read.
    """

    live = True

    def __init__(self, source: str) -> None:
        import cv2

        self.description = f"camera {source}" if source.isdigit() else f"video file {source} (looped)"
        self._device = source.isdigit()
        if not self._device and not Path(source).exists():
            raise InputError(f"--camera: {source} does not exist (give a camera index or a video/image file)")
        self._cap = cv2.VideoCapture(int(source) if self._device else source)
        first = self._grab()
        if first is None:
            self._cap.release()
            raise InputError(f"--camera: cannot read a frame from {source}")
        self._lock = threading.Lock()
        self._snap = Snapshot(0, first)
        self._stop = threading.Event()
        self.frame = _frame_of(first, source)
        self._thread = threading.Thread(target=self._run, name="wsort-tuner-camera", daemon=True)
        self._thread.start()

    def _grab(self) -> np.ndarray | None:
        import cv2

        ok, bgr = self._cap.read() if self._cap.isOpened() else (False, None)
        if not ok or bgr is None:
            return None
        rgb = np.ascontiguousarray(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
        rgb.setflags(write=False)
        return rgb

    def _run(self) -> None:
        import cv2

        period = 0.0 if self._device else 1.0 / FILE_FPS
        while not self._stop.is_set():
            t0 = time.monotonic()
            img = self._grab()
            if img is None and not self._device:  # end of the file: play it again
                self._cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
                img = self._grab()
            if img is None:
                self._stop.wait(CAMERA_RETRY_S)
                continue
            with self._lock:
                self._snap = Snapshot(self._snap.seq + 1, img)
            self._stop.wait(max(period - (time.monotonic() - t0), 0.0))

    def latest(self) -> Snapshot:
        with self._lock:
            return self._snap

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(STOP_TIMEOUT_S)
        self._cap.release()


def _frame_of(image: np.ndarray, source: str) -> Frame:
    """A frame with the nominal intrinsics of ``wsort capture --camera`` (camera pose unknown)."""
    import math

    from wsort.camera import PinholeCamera

    h, w = image.shape[:2]
    f = (w / 2) / math.tan(math.radians(NOMINAL_HFOV_DEG / 2))
    K = np.array([[f, 0, w / 2], [0, f, h / 2], [0, 0, 1.0]])
    return Frame(np.asarray(image), PinholeCamera(w, h, K), lighting="real", source=f"camera:{source}")
