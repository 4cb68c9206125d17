"""One teaching session in the simulated cell: the demonstrator shows the rule, the learner watches, then scoring.

What ``wsort teach`` runs. The world holds the teaching scene (:mod:`wsort.sim.teach_scene`); the arm is parked
(direct control: the operator's turn); the demonstrator (:mod:`wsort.sim.demonstrator`) shows one object per
colour; every ``1 / fps`` of simulated time the scene camera's image goes to the :class:`~wsort.teach.learner.
Learner` (image and time only). Afterwards, scoring compares each learned drop with where the hand really
opened and each learned box with the real container (ground truth, read here only).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wsort.config import Box2D, Cell, get_scenario
from wsort.config.rules import Rules
from wsort.sort.outcome import Event

DEFAULT_FPS = 10.0  # [Hz] of simulated time: the scene camera's frame rate while it watches (>= 10)
SETTLE_STEPS = 48  # physics steps before the reference image


@dataclass(frozen=True)
class DropScore:
    """One taught colour, scored from ground truth.

    Attributes:
        color, shape: The object.
        learned_xy: The learned drop [m] (``None``: never learned).
        true_xy: Where the demonstrator's hand opened [m].
        error_mm: Their distance [mm] (``nan``: not learned).
        in_container: The learned box lies inside the container the demonstrator used (within 2 mm).
    """

    color: str
    shape: str
    learned_xy: tuple[float, float] | None
    true_xy: tuple[float, float]
    error_mm: float
    in_container: bool
    box: Box2D | None


@dataclass(frozen=True)
class TeachResult:
    rules: Rules
    events: tuple[Event, ...]
    drops: tuple[DropScore, ...]
    frames: int
    fps: float
    sim_time_s: float
    wall_time_s: float

    def to_yaml(self) -> dict[str, Any]:
        """The session's record: success, frames, every event (state, message) and each learned drop's score."""
        def xy(v: tuple[float, float] | None) -> list[float] | None:
            return None if v is None else [round(v[0], 5), round(v[1], 5)]

        return {
            "version": 1, "success": self.success, "frames": self.frames, "fps": round(self.fps, 3),
            "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3),
            "drops": [{"color": d.color, "shape": d.shape, "learned": xy(d.learned_xy), "true_release": xy(d.true_xy),
                       "error_mm": None if math.isnan(d.error_mm) else round(d.error_mm, 3),
                       "box_in_its_container": d.in_container} for d in self.drops],
            "rules": self.rules.to_yaml()["rules"],
            "events": [{"t": round(e.t, 3), "state": e.state, "message": e.message} for e in self.events],
        }

    @property
    def success(self) -> bool:
        """Every colour demonstrated was learned within 1 cm of the true release, its box inside its container."""
        return bool(self.drops) and all(d.error_mm <= 10.0 and d.in_container for d in self.drops)


def run_teach(cell: Cell, scenario: str = "teach", *, seed: int = 0, lighting: str = "neutral",
              vision_path: str | Path | None = None, scene_calibration_path: str | Path | None = None,
              video_path: str | Path | None = None, fps: float = DEFAULT_FPS, source: str = "",
              on_event: Callable[[Event], None] | None = None, rerun_path: str | Path | None = None) -> TeachResult:
    """Run the demonstration of ``scenario`` (mode ``teach``) and learn its rule.

    Raises:
        InputError: ``scenario`` is not a teaching scenario.
        ConfigError: The vision file or the scene camera's calibration is missing or invalid, or was made with
            another robot.
    """
    import datetime as _dt

    from wsort.calibration.scene import load_scene_calibration
    from wsort.errors import InputError
    from wsort.resources import calib_path
    from wsort.sim import SimWorld
    from wsort.sim.demonstrator import Demonstrator
    from wsort.sim.teach_scene import CONTAINER_RGBA, scene_cell, teach_layout
    from wsort.teach.learner import Learner
    from wsort.vision import load_vision

    t0 = time.perf_counter()
    scn = get_scenario(cell, scenario)
    if scn.mode != "teach":
        raise InputError(f"--scenario: {scenario} is not a teaching scenario (mode {scn.mode}; teaching ones have "
                         "mode teach)")
    vision = load_vision(vision_path if vision_path is not None else calib_path("vision.yaml"))
    cal = load_scene_calibration(scene_calibration_path if scene_calibration_path is not None
                                 else calib_path(cell.scene_calibration_name), robot=cell.robot.name)
    cell = scene_cell(cell, scn)
    layout = teach_layout(cell, scn, seed)
    when = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    learner = Learner(cell, vision, cal, source=source or f"wsort teach --scenario {scenario} --seed {seed}",
                      when=when, on_event=on_event)
    video: Any = None
    recording: Any = None
    with SimWorld(cell, lighting, None, seed=seed) as world:
        for box in layout.containers:
            world.add_container(box, CONTAINER_RGBA)
        for pl in layout.demo:
            world.spawn_cube(pl)
        world.step(SETTLE_STEPS)
        t_start = world.time
        every = max(1, math.floor(cell.sim_rate_hz / fps))  # at least fps frames per second of simulated time
        steps = [0]
        if video_path is not None:
            from wsort.sim.teach_video import TeachVideo

            video = TeachVideo(video_path, cell.sim_rate_hz / every)
        if rerun_path is not None:
            from wsort.sim.teach_recording import TeachRecording

            recording = TeachRecording(rerun_path, f"wsort teach --scenario {scenario} --seed {seed}")

        def look() -> None:
            frame = world.capture_scene()
            learner.see(frame.image, world.time)  # the image and the time: nothing else of the world
            if video is not None:
                video.frame(frame.image, learner)
            if recording is not None:
                recording.frame(frame.image, learner, world.time)

        def on_step() -> None:
            steps[0] += 1
            if steps[0] % every == 0:
                look()

        try:
            look()
            releases = Demonstrator(world).demonstrate(layout, on_step)
            for _ in range(round(0.5 * cell.sim_rate_hz)):  # the scene after the last withdrawal
                world.step()
                on_step()
            rules = learner.finish(world.time)
            sim_time = world.time - t_start
        except BaseException:
            if video is not None:
                video.abort()
            if recording is not None:
                recording.abort()
            raise
        if video is not None:
            video.finish()
        if recording is not None:
            recording.finish(learner)
    drops = []
    for rel in releases:  # scoring: ground truth
        got = [x for x in learner.learned if x.rule.color == rel.color]
        true_box = layout.container_of(rel.color)
        if got:
            lx, ly = got[-1].drop_xy
            err = 1000 * math.hypot(lx - rel.xy[0], ly - rel.xy[1])
            box = got[-1].rule.place
            inside = true_box is not None and _inside(box, true_box, 0.002)
            drops.append(DropScore(rel.color, got[-1].rule.shape, (lx, ly), rel.xy, err, inside, box))
        else:
            drops.append(DropScore(rel.color, "cube", None, rel.xy, math.nan, False, None))
    return TeachResult(rules, tuple(learner.events), tuple(drops), learner.frames, cell.sim_rate_hz / every, sim_time,
                       time.perf_counter() - t0)


def _inside(a: Box2D, b: Box2D, tol: float) -> bool:
    """``a`` lies inside ``b`` up to ``tol`` [m] on every side."""
    return a.x[0] >= b.x[0] - tol and a.x[1] <= b.x[1] + tol and a.y[0] >= b.y[0] - tol and a.y[1] <= b.y[1] + tol


__all__ = ["DEFAULT_FPS", "DropScore", "TeachResult", "run_teach"]
