"""Scoring from physics: where every cube really ended up, and what touched what.

The only module that reads the simulator's ground truth (besides tests): the decision path never does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wsort.config import Box2D, Cell
from wsort.sim.world import SimCube, SimWorld
from wsort.sort.placing import Placing

RESTING_HEIGHT_TOLERANCE = 0.003  # [m] a cube's centre this close to half an edge above its support rests on it
INSIDE_MARGIN = 0.01  # [m] how far inside every pad edge a placed cube's centre must be


@dataclass(frozen=True)
class CubeScore:
    """One cube's fate.

    Attributes:
        color: Its colour.
        start: Where it was placed [m], (x, y, z).
        final: Where physics has it at the end [m].
        pad: The pad it rests on, else ``None``.
        sorted: ``pad == color``.
        inset_m: Distance of its centre inside the nearest edge of that pad [m] (``None`` off every pad).
    """

    color: str
    start: tuple[float, float, float]
    final: tuple[float, float, float]
    pad: str | None
    sorted: bool
    inset_m: float | None


def score_cube(world: SimWorld, cube: SimCube, placing: Placing | None = None) -> CubeScore:
    """One cube: on the pad of its colour, or (``placing`` by rules) resting inside its rule's box."""
    T = world.body_pose(cube.body)
    x, y, z = (float(v) for v in T[:3, 3])
    pl = cube.placement
    start = (pl.x, pl.y, world.cell.cube.edge / 2)
    if placing is not None and not placing.from_pads:
        place = cube_in_place(world, cube, placing.places)
        mine = placing.target(cube.color, "cube")
        inset = None if place is None else _inset(placing.places[place], x, y)
        return CubeScore(cube.color, start, (x, y, z), place, place is not None and place == mine, inset)
    pad = cube_on_pad(world, cube)
    inset = None if pad is None else _inset(world.cell.pads[pad].area, x, y)
    return CubeScore(cube.color, start, (x, y, z), pad, pad == cube.color, inset)


def _inset(a: Box2D, x: float, y: float) -> float:
    """Distance [m] of (x, y) inside the nearest edge of ``a``."""
    return min(x - a.x[0], a.x[1] - x, y - a.y[0], a.y[1] - y)


def cube_in_place(world: SimWorld, cube: SimCube, places: dict[str, Box2D]) -> str | None:
    """Ground truth: the name of the place (a rule's box) whose area contains the cube's centre, the cube resting
    upright on the table or on a mat there (its centre half an edge above the table or a pad's top). Scoring only."""
    T = world.body_pose(cube.body)
    x, y, z = T[:3, 3]
    cell = world.cell
    rests = (cell.cube.edge / 2, cell.pad_thickness + cell.cube.edge / 2)
    if min(abs(z - r) for r in rests) > RESTING_HEIGHT_TOLERANCE or not _upright(T[:3, :3]):
        return None
    for name, area in places.items():
        if area.contains(x, y):
            return name
    return None


def score(world: SimWorld, placing: Placing | None = None) -> list[CubeScore]:
    """Every cube of the run, including those of a sequential scenario that never appeared (not sorted); by the
    cell's pads, or by ``placing``'s rules."""
    scores = [score_cube(world, c, placing) for c in world.cubes]
    for pl in world.pending_placements:
        start = (pl.x, pl.y, world.cell.cube.edge / 2)
        scores.append(CubeScore(pl.color, start, start, None, False, None))
    return scores




def in_taught_containers(world: SimWorld, scores: list[CubeScore]) -> list[CubeScore]:
    """A teaching scene's scores: a cube counts as sorted only if it also rests inside the real container the
    demonstrator used for its colour (ground truth: the learned box might lie partly off it)."""
    import dataclasses

    layout = world.layout
    if layout is None:
        return scores
    out = []
    for s in scores:
        box = layout.container_of(s.color)
        ok = box is not None and box.contains(s.final[0], s.final[1])
        out.append(dataclasses.replace(s, sorted=s.sorted and ok))
    return out


def contacts(world: SimWorld) -> list[tuple[str, str]]:
    """Ground truth: distinct (robot link name, other body name) pairs in contact after the last step.

    Bodies are named ``table``, ``pad:<color>``, ``cube:<i>`` (index in ``world.cubes``), ``obstacle:<i>``.
    Scoring and tests only.
    """
    return sorted({(link, other) for link, other, _ in world.robot_contacts()})


def cube_in_tool(world: SimWorld, cube: SimCube) -> np.ndarray:
    """Ground truth: T_cube_to_tool [m], shape (4, 4), the cube's pose in the tool frame (scoring and tests)."""
    T_tool_to_base = world.link_pose(world.cell.robot.tool_frame)
    return np.linalg.inv(T_tool_to_base) @ world.body_pose(cube.body)


def cube_on_pad(world: SimWorld, cube: SimCube, cell: Cell | None = None) -> str | None:
    """Ground truth: the colour of the pad whose area contains the cube's centre, the cube resting on it.

    Resting: upright (within a few degrees) with its centre half an edge above the pad top. Scoring only.

    Returns:
        The pad colour, or ``None`` (off every pad, tipped over, held, or in the air).
    """
    cell = cell or world.cell
    T = world.body_pose(cube.body)
    x, y, z = T[:3, 3]
    rest_z = cell.pad_thickness + cell.cube.edge / 2
    if abs(z - rest_z) > RESTING_HEIGHT_TOLERANCE or not _upright(T[:3, :3]):
        return None
    for color, pad in cell.pads.items():
        if pad.area.contains(x, y):
            return color
    return None


def inside_margin(world: SimWorld, cube: SimCube, cell: Cell | None = None, margin: float = INSIDE_MARGIN) -> bool:
    """Ground truth: the cube rests on a pad with its centre at least ``margin`` [m] inside every edge."""
    cell = cell or world.cell
    color = cube_on_pad(world, cube, cell)
    if color is None:
        return False
    x, y = world.body_pose(cube.body)[:2, 3]
    return cell.pads[color].area.contains(x, y, margin)


def _upright(R_cube_to_base: np.ndarray, tol_rad: float = math.radians(5)) -> bool:
    """Some face of the cube points up within ``tol_rad``."""
    return float(np.max(np.abs(R_cube_to_base[2, :]))) >= math.cos(tol_rad)


_INTENDED = "the intended push"  # what set the pushed cube moving: not a violation
PUSH_TOLERANCE = 0.003  # [m] a resting cube displaced further than this was pushed
REST_SPEED = 0.002  # [m/s] a cube slower than this is at rest


class ContactAudit:
    """Watches every physics step for contacts the arm must not make (scoring and tests only).

    Allowed: the tool's links (finger pads, or the suction cup) on one cube at a time (the one being
    held). Anything else — any arm link on the table, a pad, an obstacle or a cube, the tool on the table or
    on two cubes — is a violation, recorded as ``(time [s], robot link, other body)``.

    Contacts between objects that the arm causes are violations too: the held cube touching another cube,
    and a resting cube displaced by more than :data:`PUSH_TOLERANCE` after the arm, the held cube or a cube
    set moving by them touched it (a cube pushed by another cube, knocked off a pad). A cube moved by
    something else (a fault moving it, a cube settling after a release) is not.

    A singulation push (between :meth:`begin_push` and :meth:`end_push`) is the one intended contact besides a
    grasp: the tool's links may touch the pushed cube (and no other), and that cube may be displaced. Every
    other rule holds: another link on it, the tool on a second cube, another cube displaced by the pushed
    one (sliding along a neighbour is allowed as long as the neighbour stays within :data:`PUSH_TOLERANCE`).
    """

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        self.fingers = set(world.tool.links)  # the tool's links: the finger pads, or the suction cup
        self.violations: list[tuple[float, str, str]] = []
        self.steps = 0
        self._rest: dict[int, tuple[float, float, str | None]] = {}  # body -> resting (x, y, pad or None)
        self._pushed_by: dict[int, str] = {}  # body -> what set it moving since it last rested
        self._push: str | None = None  # the body name of the cube a singulation push may move, while it is under way

    def begin_push(self, body: int) -> None:
        """A singulation push of the cube ``body`` starts: the tool may touch it and move it."""
        self._push = self.world.body_name(body)

    @property
    def pushing(self) -> bool:
        """A push is under way."""
        return self._push is not None

    def end_push(self) -> None:
        """The push is over (the arm is back at the capture pose)."""
        self._push = None

    def __call__(self, *_: object) -> None:
        self.steps += 1
        touched_cubes = set()
        by_robot: dict[str, str] = {}
        for link, other, _force in self.world.robot_contacts():
            if other == "robot":
                continue
            if link in self.fingers and other == self._push:
                by_robot.setdefault(other, _INTENDED)
                continue
            if link in self.fingers and other.startswith("cube:"):
                touched_cubes.add(other)
                continue
            if other.startswith("cube:"):
                by_robot.setdefault(other, f"the arm's {link}")
            self._add(link, other)
        pushed = {n for n, who in by_robot.items() if who == _INTENDED}  # the pushed cube, when the tool is on it
        if len(touched_cubes | pushed) > 1:
            self._add("fingers", "+".join(sorted(touched_cubes | pushed)))
        self._objects(touched_cubes, by_robot)

    def _objects(self, held: set[str], by_robot: dict[str, str]) -> None:
        """Object-object contacts caused by the arm, and resting cubes it displaced."""
        w = self.world
        names = {w.body_name(c.body): c for c in w.cubes}
        speed = {n: w.cube_speed(c) for n, c in names.items()}
        touching: set[int] = set()  # cubes something the arm set moving touches in this step
        for a, b in w.object_contacts():
            for one, two in ((a, b), (b, a)):
                if one in held:
                    self._add(f"{one} (held)", two)
                    self._pushed_by.setdefault(names[two].body, f"the held {one}")
                    touching.add(names[two].body)
                elif names[one].body in self._pushed_by and speed.get(one, 0.0) > REST_SPEED and two not in held:
                    self._pushed_by.setdefault(names[two].body, f"{one}, itself pushed")
                    touching.add(names[two].body)
        for n, who in by_robot.items():
            if n in names:
                self._pushed_by.setdefault(names[n].body, who)
                touching.add(names[n].body)
        for n, cube in names.items():
            if n in held:
                self._rest.pop(cube.body, None)
                self._pushed_by.pop(cube.body, None)
                continue
            if speed[n] >= REST_SPEED or cube.body in touching:
                continue
            x, y = (float(v) for v in w.body_pose(cube.body)[:2, 3])
            rest = self._rest.get(cube.body)
            pusher = self._pushed_by.pop(cube.body, None)
            moved = math.inf if rest is None else math.hypot(x - rest[0], y - rest[1])
            if moved <= PUSH_TOLERANCE:
                continue
            pad = cube_on_pad(w, cube)
            if rest is not None and pusher is not None and pusher != _INTENDED:
                off = f", off the {rest[2]} pad" if rest[2] is not None and pad != rest[2] else ""
                self._add(pusher, f"{n} (pushed {1000 * moved:.0f} mm{off})")
            self._rest[cube.body] = (x, y, pad)

    def _add(self, link: str, other: str) -> None:
        if len(self.violations) < 1000:
            self.violations.append((round(self.world.time, 4), link, other))

    @property
    def summary(self) -> list[str]:
        """Distinct violating pairs with the first time each was seen."""
        first: dict[tuple[str, str], float] = {}
        for t, a, b in self.violations:
            first.setdefault((a, b), t)
        return [f"{a} touched {b} at t={t:.3f} s" for (a, b), t in first.items()]
