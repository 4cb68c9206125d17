"""Where the sorting loop takes its images from: the capture pose, or a viewing pose of a watched point.

In a sequential task whose objects appear at one point (the course's E), only that point can have changed
after a release: the next image is taken from the viewing pose of least time on the arm's way
(:mod:`wsort.motion.viewing`), under the calibration carried there. Any other image (the first, one after a
failed grasp or a push, one that found nothing at the view) is taken from the capture pose, which sees the
whole recognition area.
"""

from __future__ import annotations

import numpy as np

from wsort.calibration import Calibration
from wsort.motion.planner import MotionPlanner
from wsort.motion.viewing import ViewPose, best_view, view_candidates
from wsort.vision import VisionConfig


class Viewpoints:
    """The viewing poses of one run, found when first needed.

    Args:
        planner: The run's planner (kinematics, limits).
        calibration: The pixel -> table map at the capture pose.
        vision: The vision configuration at the capture pose.
        watch_xy: The watched point [m] (``None``: every image from the capture pose).
    """

    def __init__(self, planner: MotionPlanner, calibration: Calibration, vision: VisionConfig,
                 watch_xy: tuple[float, float] | None) -> None:
        self.planner, self.calibration, self.vision, self.watch_xy = planner, calibration, vision, watch_xy
        self._views: tuple[ViewPose, ...] | None = None

    def candidates(self, q_capture: np.ndarray) -> tuple[ViewPose, ...]:
        """Every viewing pose of the watched point (``()`` without one, or when the calibration cannot be carried)."""
        if self.watch_xy is None:
            return ()
        if self._views is None:
            self._views = view_candidates(self.planner, self.calibration, self.vision, self.watch_xy, q_capture)
        return self._views

    def choose(self, q: np.ndarray, q_capture: np.ndarray, after_release: bool) -> ViewPose | None:
        """The pose of the next image from ``q``: a viewing pose right after a release, else the capture pose
        (``None``)."""
        views = self.candidates(q_capture) if after_release else ()
        return best_view(self.planner, views, q, self.watch_xy) if views and self.watch_xy is not None else None

    def configurations(self, q_capture: np.ndarray) -> np.ndarray:
        """The capture configuration and every viewing pose's [rad], shape (k, n): the task's bound takes the best."""
        return np.array([q_capture, *(v.q for v in self.candidates(q_capture))])
