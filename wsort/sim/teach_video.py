"""The video of a teaching session: what the scene camera saw, with the learner's state and tracks drawn on it.

Written atomically like the sorting video (:class:`wsort.config.atomic_output.AtomicOutput`).
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np

from wsort.config.atomic_output import AtomicOutput
from wsort.errors import InputError

FONT = cv2.FONT_HERSHEY_SIMPLEX
CAPTION_PX = 44  # [px] the caption band under the image


class TeachVideo:
    """Scene-camera frames at ``fps`` of simulated time, each with a caption (state, last message)."""

    def __init__(self, path: Any, fps: float) -> None:
        self._out = AtomicOutput(path, "--video", (".mp4", ".avi"))
        self.path = self._out.path
        self.fps = fps
        self._writer: cv2.VideoWriter | None = None

    def frame(self, image: np.ndarray, learner: Any) -> None:
        """One frame: ``image`` (RGB) and the learner's state, tracks and last event."""
        from wsort.teach.vision import project

        h, w = image.shape[:2]
        if self._writer is None:
            fourcc = cv2.VideoWriter.fourcc(*("mp4v" if self.path.suffix.lower() == ".mp4" else "MJPG"))
            self._writer = cv2.VideoWriter(str(self._out.tmp), fourcc, self.fps, (w, h + CAPTION_PX))
            if not self._writer.isOpened():
                self._out.abort()
                raise InputError(f"--video: cannot write {self.path}")
        img = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
        for tr in learner.tracks:
            u, v = project(learner.cal, np.array([[tr.last[0], tr.last[1], learner.top_z]]))[0]
            mark = (0, 200, 0) if tr.taught else (0, 0, 0) if tr.phase.value == "waiting" else (0, 140, 255)
            cv2.circle(img, (int(round(u)), int(round(v))), 11, mark, 1, cv2.LINE_AA)
        band = np.full((CAPTION_PX, w, 3), 30, np.uint8)
        last = learner.events[-1] if learner.events else None
        cv2.putText(band, f"{learner.state.value}", (8, 17), FONT, 0.5, (90, 200, 255), 1, cv2.LINE_AA)
        cv2.putText(band, f"{len(learner.learned)} learned", (w - 110, 17), FONT, 0.45, (200, 200, 200), 1, cv2.LINE_AA)
        if last is not None:
            cv2.putText(band, last.message[:90], (8, 37), FONT, 0.4, (230, 230, 230), 1, cv2.LINE_AA)
        self._writer.write(np.vstack([img, band]))

    def finish(self) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None
            self._out.commit()
        else:
            self._out.abort()

    def abort(self) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None
        self._out.abort()


__all__ = ["TeachVideo"]
