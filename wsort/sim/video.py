"""Recording a run: a fixed scene camera with the wrist camera inset, at 30 fps, through OpenCV."""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np

from wsort.camera import PinholeCamera
from wsort.cell.results import StepEvent
from wsort.errors import InputError
from wsort.sim.world import SimWorld

FPS = 30
SIZE = (640, 480)  # [px] frame width, height
INSET = (192, 144)  # [px] wrist-camera inset width, height


class VideoRecorder:
    """Writes an MP4 while a run steps the world; the file appears (atomically) when :meth:`close` is called."""

    def __init__(self, world: SimWorld, path: str | Path, fps: int = FPS) -> None:
        self.world = world
        self.path = Path(path)
        if self.path.suffix.lower() not in (".mp4", ".avi"):
            raise InputError(f"--video: expected an .mp4 or .avi path, got {self.path}")
        if not self.path.parent.is_dir():
            raise InputError(f"--video: folder {self.path.parent} does not exist")
        self._tmp = self.path.with_name(f".{self.path.stem}.tmp{self.path.suffix}")
        fourcc = cv2.VideoWriter.fourcc(*("mp4v" if self.path.suffix.lower() == ".mp4" else "MJPG"))
        self._writer = cv2.VideoWriter(str(self._tmp), fourcc, fps, SIZE)
        if not self._writer.isOpened():
            raise InputError(f"--video: cannot write {self.path}")
        self._every = max(1, round(world.cell.sim_rate_hz / fps))
        spec = world.camera
        s = INSET[0] / spec.width
        K = spec.K.copy()
        K[:2] *= s
        self._inset_cam = PinholeCamera(INSET[0], INSET[1], K)
        self.frames = 0
        self._phase = ""
        self.frame()

    def on_step(self, event: StepEvent) -> None:
        self._phase = event.phase
        if event.step % self._every == 0:
            self.frame()

    def frame(self) -> None:
        w = self.world
        scene = w.render_scene(*SIZE)
        inset = w.render(w.kin.T_camera_to_base(w.arm_q()), self._inset_cam)
        img = scene.copy()
        img[8:8 + INSET[1], SIZE[0] - 8 - INSET[0]:SIZE[0] - 8] = inset
        cv2.rectangle(img, (SIZE[0] - 9 - INSET[0], 7), (SIZE[0] - 8, 8 + INSET[1]), (255, 255, 255), 1)
        label = f"t = {w.time:6.2f} s  {self._phase}"
        cv2.putText(img, label, (10, SIZE[1] - 12), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (20, 20, 20), 2, cv2.LINE_AA)
        self._writer.write(cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2BGR))
        self.frames += 1

    def close(self) -> Path:
        if self._writer is not None:
            self.frame()
            self._writer.release()
            self._writer = None  # type: ignore[assignment]
            os.replace(self._tmp, self.path)
        return self.path
