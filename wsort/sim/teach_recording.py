"""The Rerun recording of a teaching session: what the scene camera saw, on the simulated timeline, with the
learner's states and events as text logs, its tracks over the image, and the rules it learned.

Entities: ``scene_camera/image`` (one row per frame the learner saw), ``scene_camera/image/tracks`` (the
tracked objects' last sightings, projected), ``teach/state`` (each change of the published six states),
``teach/events`` (every learner event), ``world/learned`` (each learned drop and its box, on the table, at
the end). Written atomically like every output (``.rrd``); needs ``wsort[viz]``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from wsort.sim.recording import TIMELINE, import_rerun
from wsort.sim.rrd import RrdFile


class TeachRecording(RrdFile):
    """Records a teaching session to ``path``; :meth:`frame` per scene-camera frame, then :meth:`finish`."""

    def __init__(self, path: str | Path, title: str = "wsort teach") -> None:
        rr = import_rerun()
        self.rr = rr
        self._open_rrd(rr, path, title)
        self._events = 0  # learner events logged so far
        self._state = ""
        self.counts = {"frames": 0, "events": 0}

    def frame(self, image: np.ndarray, learner: Any, t: float) -> None:
        """One frame at simulated time ``t`` [s], given after the learner saw it: the image, the learner's new
        events, its tracks (a frame the learner did not take, once it is done, is not recorded)."""
        from wsort.teach.vision import project

        rr, rec = self.rr, self.rec
        self._log_events(learner)
        if learner.frames == self.counts["frames"]:
            return
        rec.set_time(TIMELINE, duration=float(t))
        rec.log("scene_camera/image", rr.Image(image))
        self.counts["frames"] += 1
        if learner.tracks:
            pts = np.array([[tr.last[0], tr.last[1], learner.top_z] for tr in learner.tracks])
            rec.log("scene_camera/image/tracks", rr.Points2D(project(learner.cal, pts), radii=6.0,
                                                            labels=[f"{tr.color} {tr.phase.value}" for tr in learner.tracks]))

    def _log_events(self, learner: Any) -> None:
        rr, rec = self.rr, self.rec
        for ev in learner.events[self._events:]:
            rec.set_time(TIMELINE, duration=float(ev.t))
            rec.log("teach/events", rr.TextLog(f"[{ev.state}] {ev.message}", level="INFO"))
            if ev.state != self._state:
                self._state = ev.state
                rec.log("teach/state", rr.TextLog(ev.state, level="INFO"))
            self.counts["events"] += 1
        self._events = len(learner.events)

    def finish(self, learner: Any) -> None:
        """The events after the last frame, each learned drop and box, and the file moved into place."""
        if self._closed:
            return
        rr, rec = self.rr, self.rec
        try:
            self._log_events(learner)
            for k, drop in enumerate(learner.learned):
                box = drop.rule.place
                rec.log(f"world/learned/{k}_{drop.rule.color}", rr.Boxes3D(
                    centers=[[*box.center, 0.001]], half_sizes=[[box.size[0] / 2, box.size[1] / 2, 0.001]],
                    labels=[f"{drop.rule.color} {drop.rule.shape}: drop ({drop.drop_xy[0]:.3f}, {drop.drop_xy[1]:.3f})"]))
            rec.flush()
            rec.disconnect()
        except BaseException:
            self.abort()
            raise
        self._commit()


__all__ = ["TeachRecording"]
