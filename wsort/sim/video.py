"""The demo video of a run: the arm drawn from its URDF (:mod:`wsort.sim.scene_view`), a caption with the
state and the cube being handled, the wrist camera's image with its detections after each capture, and a final
frame with the result table. 30 fps of simulated time, through OpenCV.

The file appears atomically when the run ends (:meth:`VideoRecorder.finish`): it is written to a temporary file
with a unique name beside it, so two runs with the same ``--video`` never share one, and an interrupted run
(:meth:`VideoRecorder.abort`, Ctrl-C) leaves an existing video untouched.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import cv2
import numpy as np

from wsort.camera import Frame
from wsort.cell.results import StepEvent
from wsort.config.atomic_output import AtomicOutput
from wsort.errors import InputError
from wsort.sim.observer import RunObserver
from wsort.sim.world import SimWorld
from wsort.vision.annotate import _image_angle as image_angle

FPS = 30
SIZE = (640, 480)  # [px] frame width, height
CAPTION_PX = 52  # [px] the caption band under the scene
INSET = (256, 192)  # [px] wrist-camera inset width, height
INSET_HOLD_S = 1.5  # [s] of simulated time the inset stays up after a capture
FINAL_HOLD_S = 3.0  # [s] the result table is shown at the end
FONT = cv2.FONT_HERSHEY_SIMPLEX
STATE_RGB = {"capture": (90, 170, 255), "detect": (90, 170, 255), "choose": (200, 200, 200), "pick": (255, 200, 60),
             "verify_grasp": (255, 200, 60), "place": (120, 230, 120), "verify_place": (120, 230, 120),
             "done": (255, 255, 255)}
DETECTION_RGB = {"red": (255, 80, 80), "green": (80, 230, 80), "blue": (100, 150, 255)}


class VideoRecorder(RunObserver):
    """Writes the MP4 (or AVI) while a run steps the world.

    Args:
        world: The world to film (read only).
        path: ``.mp4`` or ``.avi``.
        fps: Frames per second of simulated time.

    Raises:
        InputError: Another suffix, a missing folder, or a path that cannot be written.
    """

    kind = "video"

    def __init__(self, world: SimWorld, path: Any, fps: int = FPS) -> None:
        from wsort.sim.scene_view import SceneView

        self.world = world
        self._out = AtomicOutput(path, "--video", (".mp4", ".avi"))
        self.path = self._out.path
        fourcc = cv2.VideoWriter.fourcc(*("mp4v" if self.path.suffix.lower() == ".mp4" else "MJPG"))
        self._writer: cv2.VideoWriter | None = cv2.VideoWriter(str(self._out.tmp), fourcc, fps, SIZE)
        if not self._writer.isOpened():
            self._out.abort()
            raise InputError(f"--video: cannot write {self.path}")
        self.fps = fps
        self._every = max(1, round(world.cell.sim_rate_hz / fps))
        self.view = SceneView(world, SIZE[0], SIZE[1] - CAPTION_PX)
        self.start_time = world.time  # [s] simulated time of the first frame; frame k shows start_time + k / fps
        self.frames = 0
        self._phase = ""
        self._state = "start"
        self._cube = ""
        self._message = ""
        self._shot: np.ndarray | None = None  # the last capture, with its detections once known
        self._shot_t = -math.inf
        self._shot_label = ""
        self._last: np.ndarray | None = None
        self.frame()

    # ------------------------------------------------------------------ what happens
    def on_step(self, event: StepEvent) -> None:
        self._phase = event.phase
        if event.step % self._every == 0:
            self.frame()

    def on_capture(self, frame: Frame, t: float) -> None:
        self._shot = cv2.resize(frame.image, INSET, interpolation=cv2.INTER_AREA)
        self._shot_t = t
        self._shot_label = f"wrist camera, t = {t:.2f} s"

    def on_detections(self, detections: Sequence[Any], t: float) -> None:
        if self._shot is None:
            return
        s = INSET[0] / self.world.camera.width
        img = self._shot.copy()
        for d in detections:
            side = s * math.sqrt(max(d.area_px, 1.0))
            box = cv2.boxPoints(((s * d.u, s * d.v), (side, side), math.degrees(image_angle(d.yaw_deg))))
            rgb = DETECTION_RGB.get(d.color, (255, 255, 255))
            cv2.polylines(img, [np.round(box).astype(np.int32)], True, (255, 255, 255), 1, cv2.LINE_AA)
            cv2.putText(img, d.color, (int(s * d.u - side / 2), int(s * d.v - side / 2 - 3)), FONT, 0.35, rgb, 1,
                        cv2.LINE_AA)
        self._shot = img
        self._shot_label = f"wrist camera, t = {t:.2f} s: {len(detections)} cubes"

    def on_event(self, event: Any, outcome: Any) -> None:
        super().on_event(event, outcome)
        self._state, self._message = event.state, event.message
        picks = getattr(outcome, "picks", [])
        if event.state in ("pick", "verify_grasp", "place", "verify_place") and picks:
            r = picks[-1]
            self._cube = f"{r.color} cube at ({r.xy[0]:.3f}, {r.xy[1]:.3f}), attempt {r.attempt}"
        elif event.state in ("capture", "detect", "choose", "done"):
            self._cube = ""
        if event.state == "done":
            self.frame()  # the scene at the end (the world may be closed when the result comes)

    # ------------------------------------------------------------------ frames
    def _caption(self) -> np.ndarray:
        band = np.full((CAPTION_PX, SIZE[0], 3), 28, np.uint8)
        state = self._state.replace("_", " ").upper()
        head = f"t = {self.world.time:6.2f} s"
        cv2.putText(band, head, (10, 20), FONT, 0.55, (230, 230, 230), 1, cv2.LINE_AA)
        cv2.putText(band, state, (130, 20), FONT, 0.55, STATE_RGB.get(self._state, (255, 255, 255)), 2, cv2.LINE_AA)
        (w, _), _ = cv2.getTextSize(state, FONT, 0.55, 2)
        what = self._cube or ""
        if self._phase in ("grip", "release") and self._state in ("pick", "verify_grasp", "place", "verify_place"):
            what = f"{self._phase}: {what}" if what else self._phase
        cv2.putText(band, what, (140 + w, 20), FONT, 0.5, (230, 230, 230), 1, cv2.LINE_AA)
        cv2.putText(band, self._message[:88], (10, 42), FONT, 0.42, (170, 170, 170), 1, cv2.LINE_AA)
        return band

    def _compose(self) -> np.ndarray:
        img = self.view.render()
        if self._shot is not None and self.world.time - self._shot_t <= INSET_HOLD_S:
            x0, y0 = SIZE[0] - 8 - INSET[0], 8
            img[y0:y0 + INSET[1], x0:x0 + INSET[0]] = self._shot
            cv2.rectangle(img, (x0 - 1, y0 - 1), (x0 + INSET[0], y0 + INSET[1]), (255, 255, 255), 1)
            (tw, th), _ = cv2.getTextSize(self._shot_label, FONT, 0.4, 1)
            cv2.rectangle(img, (x0 - 1, y0 + INSET[1] + 1), (x0 + tw + 6, y0 + INSET[1] + th + 8), (28, 28, 28), cv2.FILLED)
            cv2.putText(img, self._shot_label, (x0 + 3, y0 + INSET[1] + th + 4), FONT, 0.4, (230, 230, 230), 1, cv2.LINE_AA)
        return np.vstack([img, self._caption()])

    def _write(self, img: np.ndarray, times: int = 1) -> None:
        assert self._writer is not None
        bgr = cv2.cvtColor(np.ascontiguousarray(img), cv2.COLOR_RGB2BGR)
        for _ in range(times):
            self._writer.write(bgr)
        self.frames += times

    def frame(self) -> None:
        """Write one frame of the scene now."""
        if self._writer is None:
            return
        self._last = self._compose()
        self._write(self._last)

    def _result_frame(self, result: Any) -> np.ndarray:
        """The last frame, darkened, under the result table."""
        base = self._last if self._last is not None else np.zeros((SIZE[1], SIZE[0], 3), np.uint8)
        img = (base.astype(np.float32) * 0.3).astype(np.uint8)
        ok = bool(result.success)
        title = f"{result.scenario} (seed {result.seed}, {result.lighting}): {'all sorted' if ok else 'NOT all sorted'}"
        cv2.putText(img, title, (24, 46), FONT, 0.7, (120, 230, 120) if ok else (255, 110, 110), 2, cv2.LINE_AA)
        cols = (24, 120, 270, 430, 530)
        y = 90
        for x, h in zip(cols, ("colour", "start (x, y) m", "final (x, y) m", "pad", "sorted"), strict=True):
            cv2.putText(img, h, (x, y), FONT, 0.5, (200, 200, 200), 1, cv2.LINE_AA)
        for c in list(result.cubes)[:12]:
            y += 26
            row = (c.color, f"({c.start[0]:.3f}, {c.start[1]:.3f})", f"({c.final[0]:.3f}, {c.final[1]:.3f})",
                   c.pad or "-", "yes" if c.sorted else "no")
            for x, v in zip(cols, row, strict=True):
                rgb = (255, 110, 110) if v == "no" else (240, 240, 240)
                cv2.putText(img, v, (x, y), FONT, 0.5, rgb, 1, cv2.LINE_AA)
        y += 44
        lines = [f"task time {result.task_time_s:.2f} s (lower bound {result.lower_bound_s:.2f} s, ratio {result.ratio:.3f})",
                 f"{result.picks} picks, {result.retries} retries, {len(result.skipped)} skipped, "
                 f"{len(result.collisions)} arm contacts"]
        for line in lines:
            cv2.putText(img, line, (24, y), FONT, 0.55, (240, 240, 240), 1, cv2.LINE_AA)
            y += 28
        return img

    # ------------------------------------------------------------------ the end
    def finish(self, result: Any = None) -> None:
        """Write the result table (when given) after the last frame, then move the file into place."""
        if self._writer is None:
            return
        if self._last is None:
            self.frame()
        if result is not None:
            self._write(self._result_frame(result), max(1, round(FINAL_HOLD_S * self.fps)))
        self._writer.release()
        self._writer = None
        self.view.close()
        self._out.commit()

    def close(self) -> Any:
        """A last frame, then :meth:`finish` without a result table; returns the path."""
        self.frame()
        self.finish()
        return self.path

    def abort(self) -> None:
        """Stop recording and delete the temporary file: an existing video at the path is left as it was."""
        if self._writer is not None:
            self._writer.release()
            self._writer = None
            self.view.close()
        self._out.abort()


__all__ = ["FPS", "VideoRecorder"]
