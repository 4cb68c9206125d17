"""The learning cycle: watch a demonstration through the scene camera and learn where each (colour, shape) goes.

The published sorting task's controller has six states; while a person teaches, the learner moves through

    DIRECT_CONTROL -> WAITING -> GRABBING -> CARRYING -> RELEASING -> LEARNING -> WAITING ... DONE

* direct control: the arm is the operator's (it holds still); the first image is the reference (containers);
* waiting: every object rests where it was first seen in the recognition area;
* grabbing: an object is gone from (or moved off) its place with the hand there;
* carrying: it has left its place;
* releasing: it is seen again, outside the recognition area;
* learning: it has come to rest there (:data:`REST_FRAMES` sightings within :data:`REST_TOL`) and the hand has
  left it: the rule (colour, shape) -> its container's extent (else a box around the drop) is recorded, once.

Tracking, as the published work does: per colour, each detection continues the track whose last position is
nearest. Everything here comes from images, the scene camera's calibration and the vision file; nothing
from the simulator.
"""

from __future__ import annotations

import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from wsort.calibration.scene import SceneCalibration
from wsort.config import Box2D, Cell
from wsort.config.rules import Learned, Rule, Rules
from wsort.sort.outcome import Event
from wsort.sort.placing import shape_of
from wsort.teach.vision import HAND_NEAR_PX, TableView, container_extent, detect_scene, hand_distance, scene_vision
from wsort.vision import Detection, VisionConfig

log = logging.getLogger(__name__)

MOVED_TOL = 0.005  # [m] an object this far from its place has been moved
LEFT_TOL = 0.02  # [m] ... this far: it has left its place
REST_TOL = 0.0015  # [m] consecutive sightings this close: at rest
REST_FRAMES = 3  # sightings that make a rest
MISSING_FRAMES = 2  # frames without a sighting of the grabbed object: it has left its place (held, hidden)
UNSEEN_BOX = 0.05  # [m] side of the box around the drop point when no container is seen there


class LearnState(enum.Enum):
    DIRECT_CONTROL = "direct control"
    WAITING = "waiting"
    GRABBING = "grabbing"
    CARRYING = "carrying"
    RELEASING = "releasing"
    LEARNING = "learning"
    DONE = "done"


@dataclass
class Track:
    """One object followed from frame to frame: its colour, shape, where it rests and where it was seen."""

    color: str
    shape: str
    home: tuple[float, float]  # [m] where it rests (where first seen; after a release, where it landed)
    last: tuple[float, float]  # [m] its last sighting
    last_t: float
    seen: list[tuple[float, float, float]] = field(default_factory=list)  # (t [s], x, y [m]) since it was grabbed
    frames: int = 0  # frames that saw it
    taught: bool = False
    phase: LearnState = LearnState.WAITING  # where it is in the learning cycle
    missing: int = 0  # consecutive frames without it while grabbed
    streak: int = 0  # consecutive frames that saw it


@dataclass(frozen=True)
class LearnedDrop:
    """One learned rule and what it was learned from."""

    rule: Rule
    drop_xy: tuple[float, float]
    container_seen: bool
    t: float


class Learner:
    """Consumes scene-camera images (:meth:`see`) and learns the sorting rule.

    Args:
        cell: The cell (recognition area, object size).
        vision: The vision file's colours (scaled to the scene camera here).
        calibration: The scene camera's calibration to the robot.
        source: Named in each rule's ``learned.source``.
        when: ISO time of the rules (``learned.when``).
        on_event: Called with every state change and learned rule.
    """

    def __init__(self, cell: Cell, vision: VisionConfig, calibration: SceneCalibration, source: str = "",
                 when: str = "", on_event: Callable[[Event], None] | None = None) -> None:
        self.cell, self.cal = cell, calibration
        self.view = TableView.of(calibration, cell, cell.cube.edge)
        self.vision = scene_vision(vision, self.view, cell)
        self.top_z = cell.cube.edge  # [m] the objects' top faces on the table
        self.source, self.when = source, when
        self.on_event = on_event
        self.state = LearnState.DIRECT_CONTROL
        self.events: list[Event] = []
        self.tracks: list[Track] = []
        self.learned: list[LearnedDrop] = []
        self.reference: np.ndarray | None = None
        self.frames = 0
        self._event(0.0, "the arm is under direct control: the operator shows the rule; watching the scene camera")

    # ------------------------------------------------------------------ events
    def _event(self, t: float, message: str) -> None:
        ev = Event(t, self.state.value, message)
        self.events.append(ev)
        log.info("[t=%6.2f s] %-14s %s", t, ev.state, message)
        if self.on_event is not None:
            self.on_event(ev)

    def _to(self, state: LearnState, t: float, message: str) -> None:
        self.state = state
        self._event(t, message)

    # ------------------------------------------------------------------ tracking
    def _associate(self, dets: list[Detection], t: float) -> dict[int, Detection]:
        """Per colour, each detection continues the track whose last sighting is nearest (greedy, nearest pair
        first); a detection left over starts a track. Returns track index -> its detection in this frame."""
        out: dict[int, Detection] = {}
        for color in dict.fromkeys(d.color for d in dets):
            mine = [d for d in dets if d.color == color and d.table_xy is not None]
            idx = [i for i, tr in enumerate(self.tracks) if tr.color == color]
            pairs = sorted((math.dist(self.tracks[i].last, d.table_xy), i, j) for i in idx  # type: ignore[arg-type]
                           for j, d in enumerate(mine))
            used_t, used_d = set(), set()
            for _, i, j in pairs:
                if i in used_t or j in used_d:
                    continue
                used_t.add(i)
                used_d.add(j)
                out[i] = mine[j]
            for j, d in enumerate(mine):
                if j not in used_d and (self.frames == 1 or not idx):  # objects of the reference image
                    xy = (float(d.table_xy[0]), float(d.table_xy[1]))  # type: ignore[index]
                    self.tracks.append(Track(color, shape_of(d), xy, xy, t))
                    out[len(self.tracks) - 1] = d
        for i, d in out.items():
            tr = self.tracks[i]
            tr.last = (float(d.table_xy[0]), float(d.table_xy[1]))  # type: ignore[index]
            tr.last_t = t
            tr.frames += 1
        return out

    # ------------------------------------------------------------------ one frame
    def see(self, image: np.ndarray, t: float) -> None:
        """One scene-camera image taken at cell time ``t`` [s]."""
        if self.state is LearnState.DONE:
            return
        self.frames += 1
        dets = detect_scene(image, self.view, self.vision)
        near = hand_distance(image)
        if self.state is LearnState.DIRECT_CONTROL:
            self.reference = image.copy()
            self._to(LearnState.WAITING, t, f"reference image taken; {len(dets)} objects seen: " +
                     ", ".join(f"{d.color} {_fmt(d.table_xy)}" for d in dets))
        seen = self._associate(dets, t)

        def hand_at(xy: tuple[float, float]) -> bool:
            from wsort.teach.vision import project

            u, v = project(self.cal, np.array([[xy[0], xy[1], self.top_z]]))[0]
            iu, iv = int(np.clip(round(u), 0, near.shape[1] - 1)), int(np.clip(round(v), 0, near.shape[0] - 1))
            return bool(near[iv, iu] < HAND_NEAR_PX)

        area = self.cell.recognition_area
        for i, tr in enumerate(self.tracks):  # each object on its own: the hand may pass over others on its way
            if tr.taught:
                continue
            d = seen.get(i)
            if d is not None:
                tr.seen.append((t, *tr.last))
                tr.streak += 1
            else:
                tr.streak = 0
            if tr.phase is LearnState.WAITING:
                if not area.contains(*tr.home):
                    continue
                moved = d is None or math.dist(tr.home, tr.last) > MOVED_TOL
                if moved and hand_at(tr.home):
                    tr.phase, tr.missing, tr.seen = LearnState.GRABBING, 0, []
                    self._to(LearnState.GRABBING, t, f"the hand takes the {tr.color} {tr.shape} at {_fmt(tr.home)}")
            elif tr.phase is LearnState.GRABBING:
                # taken once the hand has left the object's place and the object is not there (a hand passing
                # over it only hides it for a while)
                tr.missing = 0 if d is not None else tr.missing + 1
                if hand_at(tr.home):
                    continue
                if d is not None and math.dist(tr.home, tr.last) <= MOVED_TOL:
                    tr.phase = LearnState.WAITING
                    self._to(LearnState.WAITING, t, f"the {tr.color} {tr.shape} was not taken (the hand passed over it)")
                elif tr.missing >= MISSING_FRAMES or (d is not None and math.dist(tr.home, tr.last) > LEFT_TOL):
                    tr.phase = LearnState.CARRYING
                    self._to(LearnState.CARRYING, t, f"the {tr.color} {tr.shape} is carried")
            elif tr.phase is LearnState.CARRYING:
                if d is not None and not area.contains(*tr.last, margin=-0.01):
                    tr.phase = LearnState.RELEASING
                    self._to(LearnState.RELEASING, t, f"the {tr.color} {tr.shape} is over {_fmt(tr.last)}, outside "
                             "the recognition area")
            elif tr.phase is LearnState.RELEASING:
                rest = tr.seen[-REST_FRAMES:]
                still = tr.streak >= REST_FRAMES and all(math.dist(rest[-1][1:], x[1:]) <= REST_TOL for x in rest)
                if still and not hand_at(tr.last):
                    tr.phase = LearnState.LEARNING
                    self._to(LearnState.LEARNING, t, f"the {tr.color} {tr.shape} rests at {_fmt(tr.last)}; the hand "
                             "has left it")
                    self._learn(tr, rest, t)
        if self.tracks and all(x.taught for x in self.tracks):
            self._to(LearnState.DONE, t, f"every object seen was taught: {len(self.learned)} rules")
        elif self.state is LearnState.LEARNING or (self.state is not LearnState.WAITING and self.active is None):
            self._to(LearnState.WAITING, t, "waiting for the next object")

    @property
    def active(self) -> Track | None:
        """The object being shown (grabbed, carried or released, not yet learned), if any."""
        busy = [tr for tr in self.tracks if not tr.taught and tr.phase is not LearnState.WAITING]
        return busy[-1] if busy else None

    def _learn(self, tr: Track, rest: list[tuple[float, float, float]], t: float) -> None:
        drop = (float(np.mean([s[1] for s in rest])), float(np.mean([s[2] for s in rest])))
        assert self.reference is not None  # set by the first frame
        box = container_extent(self.reference, self.cal, drop, self.cell.pad_thickness)
        seen = box is not None
        if box is None:
            h = UNSEEN_BOX / 2
            box = Box2D((drop[0] - h, drop[0] + h), (drop[1] - h, drop[1] + h))
        box = Box2D((round(box.x[0], 4), round(box.x[1], 4)), (round(box.y[0], 4), round(box.y[1], 4)))  # 0.1 mm
        drop = (round(drop[0], 4), round(drop[1], 4))
        rule = Rule(tr.color, tr.shape, box, Learned("demonstration", self.when, drop, max(1, tr.frames), self.source))
        self.learned = [x for x in self.learned if (x.rule.color, x.rule.shape) != (tr.color, tr.shape)]
        self.learned.append(LearnedDrop(rule, drop, seen, t))
        tr.taught, tr.home = True, drop
        c, s = box.center, box.size
        self._event(t, f"learned: {tr.color} {tr.shape} -> drop {_fmt(drop)}, "
                    + (f"container {s[0] * 1000:.0f} x {s[1] * 1000:.0f} mm at {_fmt(c)}" if seen
                       else f"no container seen there: a {UNSEEN_BOX * 1000:.0f} mm box around the drop"))

    def finish(self, t: float) -> Rules:
        """End of the demonstration: the rules learned (a colour seen but never shown is reported)."""
        for tr in self.tracks:
            if not tr.taught and self.cell.recognition_area.contains(*tr.home):
                self._event(t, f"the {tr.color} {tr.shape} at {_fmt(tr.home)} was never shown: no rule for it")
        if self.state is not LearnState.DONE:
            self._to(LearnState.DONE, t, f"the demonstration ended: {len(self.learned)} rules")
        return Rules(tuple(x.rule for x in self.learned))


def _fmt(xy: tuple[float, float] | None) -> str:
    return "(?)" if xy is None else f"({xy[0]:.3f}, {xy[1]:.3f})"


__all__ = ["LearnState", "LearnedDrop", "Learner", "Track"]
