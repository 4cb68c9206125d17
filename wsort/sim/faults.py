"""Fault injection: a :class:`FaultyCell` wraps a :class:`~wsort.sim.cell.SimCell` and makes things go wrong.

The loop drives the wrapper exactly as it drives any cell; nothing tells it a fault happened. It has to
notice from what it sees (grasp check, placement check, re-detection) or from a command that never returns
(its per-command timeout). The wrapper uses the simulator to inject the faults, and keeps a log of what it
did (:attr:`FaultyCell.records`) that only scoring reads, to say what happened to each cube.

Faults (each at most once per run unless said otherwise, chosen deterministically from the seed):

* ``slip``: the held cube's friction drops to 0 once it is 1 cm off the table on its way to a pad; it
  slides out of the fingers and falls back onto the table (its friction, and its contact with the fingers,
  are restored once it is out).
* ``bump``: right after the first capture a cube is pushed 4 cm (to a free spot inside the recognition area).
* ``light``: every capture after the first is taken under the next lighting preset (warm, cold, dim, ...).
* ``noise``: Gaussian pixel noise (:data:`NOISE_SIGMA` grey levels) on every image.
* ``occlude``: in the first capture a grey object covers half of one cube's top face.
* ``missing``: right after the first capture a cube vanishes from the table.
* ``hang``: after the first cube has been released on a pad, the cell stops answering: its next command
  blocks until the cell is stopped.
* ``jam``: at the first release of a held object the tool does not let go: the fingers stay closed on it (as a
  cube turned in the grasp once jammed them in PyBullet), or the vacuum stays on; the next release works.
"""

from __future__ import annotations

import dataclasses
import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.camera import Frame
from wsort.cell.interface import CellStopped
from wsort.cell.results import ExecutionResult, StepEvent, ToolReading
from wsort.cell.wrapper import CellWrapper
from wsort.errors import InputError
from wsort.motion.trajectory import Trajectory
from wsort.sim.cell import SimCell
from wsort.sim.world import SimCube, SimWorld

FAULTS = ("slip", "bump", "light", "noise", "occlude", "missing", "hang", "jam")
SLIP_LIFT = 0.01  # [m] the held cube slips once its bottom is this far above the table
SLIP_CLEARANCE = 0.005  # [m] a slipping cube this far from the tool is out of the fingers
BUMP_DISTANCE = 0.04  # [m] how far a bumped cube is pushed
BUMP_CLEARANCE = 0.04  # [m] centre distance the pushed cube keeps from every other cube
BUMP_AREA_INSET = 0.025  # [m] the pushed cube stays this far inside the recognition area
NOISE_SIGMA = 6.0  # [grey levels] standard deviation of the ``noise`` fault
OCCLUDER_RGB = (128, 128, 128)  # a grey object: no hue any vision file detects
LANDED_SPEED = 0.01  # [m/s] a fallen cube slower than this, resting on the table, has landed


def parse_faults(text: str | Sequence[str] | None) -> tuple[str, ...]:
    """``"slip,bump"`` (or a sequence of names) -> the fault names, checked, in the order given, no repeats.

    Raises:
        InputError: An unknown fault name (``--fault``), with the known ones.
    """
    if text is None:
        return ()
    names = [t.strip() for t in (text.split(",") if isinstance(text, str) else text)]
    out: list[str] = []
    for name in names:
        if not name:
            continue
        if name not in FAULTS:
            raise InputError(f"--fault: unknown fault {name!r}; known: {', '.join(FAULTS)}")
        if name not in out:
            out.append(name)
    return tuple(out)


@dataclass(frozen=True)
class FaultRecord:
    """One fault as injected (scoring's view, never the loop's).

    Attributes:
        name: The fault (:data:`FAULTS`).
        t: Cell time of the injection [s].
        body: The cube's PyBullet body (``None``: no particular cube).
        detail: What was done, for people.
        xy: Where the cube was left by the fault (pushed to, landed at, vanished from) [m], or ``None``.
    """

    name: str
    t: float
    body: int | None
    detail: str
    xy: tuple[float, float] | None = None


class FaultyCell(CellWrapper):
    """A :class:`SimCell` with faults.

    Args:
        sim: The cell to wrap (its ``on_step`` must call :meth:`on_step`, see :func:`wsort.sim.episode.run_sort`).
        world: The world behind it (for injecting, never for telling the loop).
        faults: Fault names (:data:`FAULTS`).
        seed: Seed of the choices (which cube, which direction, the noise).
    """

    def __init__(self, sim: SimCell, world: SimWorld, faults: Sequence[str], seed: int = 0) -> None:
        super().__init__(sim)
        self.sim = sim
        self.world = world
        self.faults = parse_faults(faults)
        self.records: list[FaultRecord] = []
        self.removed: list[tuple[SimCube, tuple[float, float, float]]] = []  # cubes the ``missing`` fault took
        self._rng = np.random.default_rng(seed + 104729)
        self._captures = 0
        self._done: set[str] = set()
        self._slip: tuple[str, SimCube] | None = None  # (phase, cube) of a slip under way
        self._released_held = False
        self._slip_record = -1
        self._unblock = threading.Event()

    # ------------------------------------------------------------------ helpers
    def _on(self, name: str) -> bool:
        """The fault is asked for and not yet done (the once-per-run ones)."""
        return name in self.faults and name not in self._done

    def _record(self, name: str, cube: SimCube | None, detail: str, xy: tuple[float, float] | None = None) -> None:
        self.records.append(FaultRecord(name, round(self.world.time, 4), None if cube is None else cube.body, detail, xy))

    def _cubes_in_area(self) -> list[SimCube]:
        area = self.world.cell.recognition_area
        out = []
        for c in self.world.cubes:
            pos, _ = self.world.cube_pose(c)
            if area.contains(float(pos[0]), float(pos[1])) and pos[2] < self.world.cell.cube.edge:
                out.append(c)
        return out

    def _held_cube(self) -> SimCube | None:
        """Ground truth: the cube the tool's links touch, if one."""
        links = set(self.world.tool.links)
        names = {link_other[1] for link_other in ((lk, o) for lk, o, _ in self.world.robot_contacts()) if link_other[0] in links}
        for i, c in enumerate(self.world.cubes):
            if f"cube:{i}" in names:
                return c
        return None

    def _hang_if_due(self) -> None:
        if self._on("hang") and self._released_held:
            self._done.add("hang")
            self._record("hang", None, "the cell stopped answering (a command blocked until the cell was stopped)")
        if "hang" in self._done:
            self._unblock.wait()
            raise CellStopped("the cell was stopped")

    # ------------------------------------------------------------------ the wrapped interface
    def stop(self) -> None:
        self._unblock.set()
        self.sim.stop()

    def arm_q(self) -> np.ndarray:
        self._hang_if_due()
        return self.sim.arm_q()

    def tool_reading(self) -> ToolReading:
        self._hang_if_due()
        return self.sim.tool_reading()

    def holds(self) -> bool:
        self._hang_if_due()
        return self.sim.holds()

    def capture(self) -> Frame:
        self._hang_if_due()
        self._captures += 1
        if "light" in self.faults and self._captures > 1:
            self._change_light()
        frame = self.sim.capture()
        if "noise" in self.faults:
            frame = self._noisy(frame)
        if self._on("occlude"):
            frame = self._occlude(frame)
        if self._captures == 1:
            if self._on("bump"):
                self._bump()
            if self._on("missing"):
                self._vanish()
        return frame

    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        self._hang_if_due()
        if self._on("slip") and self._slip is None and self.sim.holds():
            cube = self._held_cube()
            if cube is not None:
                self._slip = ("armed", cube)
        try:
            return self.sim.execute(trajectory)
        finally:
            if self._slip is not None and self._slip[0] == "armed":
                self._slip = None  # the move ended before the cube was high enough: try the next one

    def grip(self) -> ToolReading:
        self._hang_if_due()
        return self.sim.grip()

    def release(self) -> ToolReading:
        self._hang_if_due()
        held = self.sim.holds()
        if held and self._on("jam"):
            return self._jam()
        reading = self.sim.release()
        self._released_held = self._released_held or held
        return reading

    def wait(self, seconds: float) -> None:
        self._hang_if_due()
        self.sim.wait(seconds)

    def request_placement(self, color: str, xy: tuple[float, float], message: str) -> None:
        self._hang_if_due()
        self.sim.request_placement(color, xy, message)

    def request_removal(self, message: str) -> None:
        self.sim.request_removal(message)

    # ------------------------------------------------------------------ physics-side faults
    def on_step(self, _ev: StepEvent | None = None) -> None:
        """Called after every physics step: drives a slip under way."""
        if self._slip is None:
            return
        phase, cube = self._slip
        w, edge = self.world, self.world.cell.cube.edge
        pos, _ = w.cube_pose(cube)
        if phase == "armed" and pos[2] - edge / 2 > SLIP_LIFT:
            w.set_cube_friction(cube, 0.0)
            w.set_tool_collision(cube, False)  # the friction anchors' contact points go with the friction
            self._done.add("slip")
            self._slip = ("slipping", cube)
            self._slip_record = len(self.records)
            self._record("slip", cube, f"{cube.color} cube's friction dropped to 0 at {pos[2] - edge / 2:.3f} m over "
                         "the table, on its way to the pad")
        elif phase == "slipping" and w.tool_clearance(cube) >= SLIP_CLEARANCE:
            w.set_cube_friction(cube, None)  # out of the fingers: it falls with its own friction again
            w.set_tool_collision(cube, True)
            self._slip = ("falling", cube)
        elif phase == "falling" and w.cube_speed(cube) < LANDED_SPEED and pos[2] < edge:
            self._slip = None
            i = self._slip_record
            self.records[i] = dataclasses.replace(self.records[i], xy=(round(float(pos[0]), 4), round(float(pos[1]), 4)))

    def _jam(self) -> ToolReading:
        """The ``jam`` fault's release: the tool does not let go (see the module docstring)."""
        self._done.add("jam")
        what = "the fingers stayed closed" if self.world.tool.kind == "two_finger" else "the vacuum stayed on"
        self._record("jam", self._held_cube(), f"{what} at a release")
        self.sim.wait(self.world.cell.tool.actuation_time)  # the release command's time, the tool as it was
        return self.sim.tool_reading()

    def _bump(self) -> None:
        cubes = self._cubes_in_area()
        if not cubes:
            return
        cube = cubes[int(self._rng.integers(len(cubes)))]
        pos, _ = self.world.cube_pose(cube)
        area = self.world.cell.recognition_area
        others = [self.world.cube_pose(c)[0][:2] for c in self.world.cubes if c is not cube]
        start = float(self._rng.uniform(0, 2 * math.pi))
        for k in range(16):
            a = start + k * math.pi / 8
            x, y = pos[0] + BUMP_DISTANCE * math.cos(a), pos[1] + BUMP_DISTANCE * math.sin(a)
            if area.contains(x, y, BUMP_AREA_INSET) and all(np.hypot(x - o[0], y - o[1]) >= BUMP_CLEARANCE for o in others):
                self.world.move_cube(cube, float(x), float(y))
                self._done.add("bump")
                self._record("bump", cube, f"{cube.color} cube pushed {100 * BUMP_DISTANCE:.0f} cm from "
                             f"({pos[0]:.3f}, {pos[1]:.3f}) to ({x:.3f}, {y:.3f}) after the capture",
                             (round(float(x), 4), round(float(y), 4)))
                return

    def _vanish(self) -> None:
        cubes = self._cubes_in_area()
        if not cubes:
            return
        cube = cubes[int(self._rng.integers(len(cubes)))]
        pos, _ = self.world.cube_pose(cube)
        self.world.remove_cube(cube)
        self.removed.append((cube, (float(pos[0]), float(pos[1]), float(pos[2]))))
        self._done.add("missing")
        self._record("missing", cube, f"{cube.color} cube at ({pos[0]:.3f}, {pos[1]:.3f}) vanished after the capture",
                     (round(float(pos[0]), 4), round(float(pos[1]), 4)))

    def _change_light(self) -> None:
        from wsort.config import lighting_names, load_lighting

        names = lighting_names()
        cur = self.world.lighting.name
        nxt = names[(names.index(cur) + 1) % len(names)] if cur in names else names[0]
        self.world.lighting = load_lighting(nxt)
        self._record("light", None, f"lighting changed from {cur} to {nxt} before capture {self._captures}")

    # ------------------------------------------------------------------ image-side faults
    def _noisy(self, frame: Frame) -> Frame:
        noisy = frame.image.astype(np.float64) + self._rng.normal(0.0, NOISE_SIGMA, frame.image.shape)
        if "noise" not in self._done:
            self._done.add("noise")
            self._record("noise", None, f"Gaussian pixel noise, sigma {NOISE_SIGMA:g} grey levels, on every capture")
        return dataclasses.replace(frame, image=np.clip(np.rint(noisy), 0, 255).astype(np.uint8))

    def _occlude(self, frame: Frame) -> Frame:
        cubes = self._cubes_in_area()
        if not cubes or frame.T_camera_to_base is None:
            return frame
        cube = cubes[int(self._rng.integers(len(cubes)))]
        pos, _ = self.world.cube_pose(cube)
        edge = self.world.cell.cube.edge
        corners = np.array([[pos[0] + dx, pos[1] + dy, edge] for dx in (-edge, edge) for dy in (-edge, edge)])
        uv = frame.camera.project(corners, frame.T_camera_to_base, distort=True)
        centre = frame.camera.project(np.array([[pos[0], pos[1], edge]]), frame.T_camera_to_base, distort=True)[0]
        u0, u1 = int(np.floor(uv[:, 0].min())), int(np.ceil(uv[:, 0].max()))
        v0, v1 = int(np.floor(centre[1])), int(np.ceil(uv[:, 1].max()))
        image = frame.image.copy()
        h, w = image.shape[:2]
        image[max(v0, 0):min(v1, h), max(u0, 0):min(u1, w)] = OCCLUDER_RGB
        self._done.add("occlude")
        self._record("occlude", cube, f"a grey object covered half of the {cube.color} cube at ({pos[0]:.3f}, "
                     f"{pos[1]:.3f}) in capture {self._captures}")
        return dataclasses.replace(frame, image=image)


__all__ = ["FAULTS", "FaultRecord", "FaultyCell", "parse_faults"]
