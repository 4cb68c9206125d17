"""What the loop needs to know about each object it sees: its kind, where it goes, how the planner models it.

The planner models every object as a box (:mod:`wsort.motion.collision`); here each kind gets a planner whose
"cube" is the kind's box (:func:`plan_size`: a cube's own, a ball's inscribed square), its grasp at the object's
measured top less the tool's ``grasp_depth`` (a ball on a pile is grasped at its own top, from the camera's
view), and its release over a container high enough that the object clears the walls and drops in. Places come
from the loop's :class:`~wsort.sort.placing.Placing` (the sorting rule by colour and shape, or the cell's pad of
the colour).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from wsort.config import Cell
from wsort.config.cell import Box2D, CubeSpec
from wsort.config.objects import Container, ObjectKind
from wsort.errors import UnreachableError
from wsort.motion.collision import Obstacle
from wsort.motion.planner import MotionPlanner, PlannerOptions
from wsort.sort.outcome import xy_of
from wsort.sort.placing import Placing
from wsort.vision import Detection

if TYPE_CHECKING:
    from wsort.calibration.camera_pose import CameraPose

DROP_CLEARANCE = 0.02  # [m] an object released over a container: its bottom this far above the walls' top and
# above the top of an object of its kind lying in there (the objects dropped in roll: the planner cannot model them)
DROP_MARGIN = 0.008  # [m] a dropped object's footprint this far inside a container's walls at least
KIND_SIZE_TOLERANCE = 0.3  # a detection looking this share smaller than a kind on the table is not of that kind
MAX_PILE_LAYERS = 4.0  # ... nor one whose size, for that kind, puts its top higher than this many of its heights
SUPPORT_GAP = 0.02  # [m] an object whose top is within this of another's bottom, and touching, supports it
LIFT_CLEARANCE = 0.015  # [m] a held object out of a pile rises straight its own height and this much


@dataclasses.dataclass(frozen=True)
class Place:
    """Where an object goes: the place's name (:attr:`Placing.places`: a pad's colour, a rule's place) and its
    box in the cell frame [m]."""

    name: str
    area: Box2D


class ObjectPlanning:
    """Kinds, places and per-kind planners of one run.

    Args:
        cell: The cell (its kinds, pads, containers).
        options: Planner options of the run.
        placing: Where each (colour, shape) goes (:class:`~wsort.sort.placing.Placing`: the cell's pads, or a
            sorting rule's places); default the pads.
        containers: The containers standing on the table (planning obstacles; a place inside one is dropped into).
    """

    def __init__(self, cell: Cell, options: PlannerOptions | None = None, placing: Placing | None = None,
                 containers: Iterable[Container] = ()) -> None:
        self.cell = cell
        self.options = options or PlannerOptions()
        self.placing = placing if placing is not None else Placing.of(cell)
        self.containers = tuple(containers)
        self._planners: dict[tuple[str, float], MotionPlanner] = {}
        self._drops: dict[str, int] = {}  # objects dropped into each container place so far

    # ------------------------------------------------------------------ kinds and places
    def kind_of(self, d: Detection) -> ObjectKind:
        """The cell's kind of ``d``'s shape nearest its measured size (the cube when it has none): the kind
        :func:`wsort.vision.sizes.measure` took for its height."""
        of_shape = [k for k in self.cell.kinds.values() if k.shape == d.shape]
        if not of_shape:
            return self.cell.kind("cube")
        if d.size_m is None:
            return of_shape[0]
        return min(of_shape, key=lambda k: abs(k.size - (d.size_m or 0.0)))

    def unknown_kind(self, d: Detection) -> str | None:
        """Why ``d`` is no object the cell sorts, else ``None``: no kind of its shape that could look as large as
        it does. ``size_m`` assumes the object rests on the table, and one on a pile looks larger, so a kind
        fits when ``size_m`` is at least ``1 - KIND_SIZE_TOLERANCE`` of its size and the height that its apparent
        size then gives is at most :data:`MAX_PILE_LAYERS` of its heights."""
        if d.size_m is None:
            return None
        of_shape = [k for k in self.cell.kinds.values() if k.shape == d.shape]
        kind = self.kind_of(d)
        fits = (kind in of_shape and d.size_m >= (1 - KIND_SIZE_TOLERANCE) * kind.size
                and (d.height_m is None or d.height_m <= MAX_PILE_LAYERS * kind.height))
        if fits:
            return None
        known = ", ".join(f"{k.name} {1000 * k.size:.0f} mm" for k in of_shape) or "none"
        return f"no kind of the cell is a {d.shape} that looks {1000 * d.size_m:.0f} mm wide ({d.shape}s: {known})"

    def place_for(self, color: str, shape: str) -> Place | None:
        """Where an object of ``color`` and ``shape`` goes (``None``: no rule, or no pad of the colour)."""
        name = self.placing.target(color, shape)
        return None if name is None else Place(name, self.placing.places[name])

    def drops_into(self, name: str | None) -> bool:
        """Whether the place ``name`` lies in a container (objects are dropped in over its walls)."""
        area = self.placing.places.get(name) if name is not None else None
        return area is not None and self.container_at(area) is not None

    def container_at(self, area: Box2D) -> Container | None:
        """The container whose inside holds the centre of ``area`` (a place dropped into over its walls)."""
        cx, cy = area.center
        return next((c for c in self.containers if c.contains(cx, cy)), None)

    # ------------------------------------------------------------------ planners
    def top_of(self, d: Detection) -> float:
        """The height of ``d``'s top [m]: measured (a pile), never below resting on the table. A cube's measured
        top counts only when it says the cube lies on another (a top face's edge in pixels is too coarse to
        move the fingers' grasp of a cube on the table)."""
        from wsort.vision.sizes import cube_on_another

        kind = self.kind_of(d)
        if d.height_m is None or (d.shape == "cube" and not cube_on_another(d, kind)):
            return kind.height
        return max(d.height_m, kind.height)

    def planner(self, kind: ObjectKind, place: Place | None = None) -> MotionPlanner:
        """A planner whose cube is ``kind``'s bounding box, releasing over ``place`` (into its container)."""
        depth = self.cell.tool.grasp_depth
        release_extra = 0.0
        if place is not None:
            box = self.container_at(place.area)
            if box is not None:  # over the walls, and over an object as tall as this one already in there
                release_extra = max(box.wall_height, kind.height) + DROP_CLEARANCE - self.cell.pad_thickness
        key = (kind.name, round(release_extra, 6))
        if key not in self._planners:
            cube = CubeSpec(plan_size(kind), kind.mass,
                            kind.lateral_friction, kind.rolling_friction, kind.spinning_friction)
            cell = dataclasses.replace(self.cell, cube=cube)
            opts = dataclasses.replace(self.options, grasp_height=kind.height - depth)
            if kind.shape != "cube" or self.containers:
                # out of a pile or a container: straight up until the held object clears neighbours as tall
                # as it and the walls, before it moves sideways
                lift = max(opts.lift_straight, kind.height + LIFT_CLEARANCE,
                           max((c.wall_height for c in self.containers), default=0.0) + LIFT_CLEARANCE)
                # and every transfer height raised by how much taller it is than the cube they were chosen for
                # (a held 60 mm ball hangs 40 mm lower under the tool than a 2 cm cube)
                rise = max(kind.height - self.cell.cube.edge, 0.0) + max(
                    (c.wall_height for c in self.containers), default=0.0)
                # (its lift leans no more than open fingers do: 2 m/m over a tall lift would be mostly sideways)
                opts = dataclasses.replace(opts, lift_straight=lift, clear_height=opts.clear_height + rise,
                                           carry_clear_height=opts.carry_clear_height + rise,
                                           transfer_heights=tuple(h + rise for h in opts.transfer_heights),
                                           carry_straight_lean=min(opts.carry_straight_lean, opts.straight_lean))
            pl = MotionPlanner(cell, opts, self.placing.places)
            pl.z_release += release_extra
            self._planners[key] = pl
        return self._planners[key]

    def drop_slots(self, kind: ObjectKind, place: Place) -> list[tuple[float, float]]:
        """Where objects of ``kind`` are released over a container's place: spots along its longer side, a
        ``kind.size`` apart, each at least the object's radius and :data:`DROP_MARGIN` inside the walls (the
        planner's pad slots are for cubes: 3 cm off a 125 mm bin's centre, a ball would land on the wall)."""
        (cx, cy), (sx, sy) = place.area.center, place.area.size
        long_x = sx >= sy
        half = (sx if long_x else sy) / 2 - kind.footprint_radius - DROP_MARGIN
        n = max(1, int(2 * half // kind.size) + 1)
        offsets = [0.0] if n == 1 else [-half + 2 * half * i / (n - 1) for i in range(n)]
        return [(cx + o, cy) if long_x else (cx, cy + o) for o in offsets]

    def place_plan(self, d: Detection, place: Place, q_start: Any, then: Any = None) -> Callable[[list[Obstacle]], Any]:
        """``plan(obstacles) -> Move`` of the place of ``d``: onto a pad as the planner chooses, or dropped into
        a container at its next drop slot (the k-th object into it at slot k, the others tried in turn);
        ``then``: where the arm goes next (:meth:`MotionPlanner.plan_place`)."""
        kind = self.kind_of(d)
        planner = self.planner(kind, place)
        if self.container_at(place.area) is None:
            return lambda obs: planner.plan_place(q_start, place.name, obs, then=then)
        slots = self.drop_slots(kind, place)
        k = self._drops.get(place.name, 0)
        order = slots[k % len(slots):] + slots[:k % len(slots)]

        def plan(obs: list[Obstacle]) -> Any:
            from wsort.errors import PlanningError, UnreachableError

            for i, xy in enumerate(order):
                try:
                    move = planner.plan_place(q_start, place.name, obs, xy=xy, then=then)
                except (PlanningError, UnreachableError):
                    if i == len(order) - 1:
                        raise
                    continue
                self._drops[place.name] = k + 1
                return move
            raise AssertionError("unreachable")

        return plan

    def next_grasps(self, queue: Sequence[Detection], q: np.ndarray, place: str) -> np.ndarray | None:
        """The grasp goals [rad] of the object picked next (``queue[0]``), shape (k, n), for the place on ``place``
        to choose its slot and wrist turn toward (:meth:`MotionPlanner.plan_place`'s ``then``); ``None`` when
        nothing is queued (the arm looks again next), it has no grasp, or it goes to the same place: there the
        next place needs a free slot beside this one, and drawn toward the same corner the two crowd it (on the
        Panda's wide fingers, the second release knocked the first cube off its pad)."""
        if not queue:
            return None
        nxt = queue[0]
        nxt_place = self.place_for(nxt.color, nxt.shape)
        if nxt_place is None or nxt_place.name == place:
            return None
        x, y = xy_of(nxt)
        z = self.top_of(nxt) - self.cell.tool.grasp_depth
        try:
            return self.planner(self.kind_of(nxt), None).grasp_goals(q, x, y, z, math.radians(nxt.yaw_deg))
        except UnreachableError:
            return None

    def pick_planner(self, d: Detection) -> MotionPlanner:
        """The planner of ``d``'s pick: its kind's, its grasp at ``d``'s measured top."""
        kind = self.kind_of(d)
        pl = self.planner(kind, None)
        pl.z_grasp = self.top_of(d) - self.cell.tool.grasp_depth
        return pl

    def with_options(self, options: PlannerOptions) -> ObjectPlanning:
        out = ObjectPlanning(self.cell, options, self.placing, self.containers)
        out._drops = dict(self._drops)
        return out

    # ------------------------------------------------------------------ obstacles
    def object_obstacles(self, dets: Sequence[Detection], margin: float) -> list[Obstacle]:
        """The objects seen, each its kind's box at its measured height, inflated by ``margin`` [m]."""
        out = []
        for d in dets:
            if d.table_xy is None:
                continue
            kind = self.kind_of(d)
            bottom = self.top_of(d) - kind.height
            s = plan_size(kind)
            ob = Obstacle(f"{d.color} {d.shape} at ({d.table_xy[0]:.3f}, {d.table_xy[1]:.3f})",
                          (d.table_xy[0], d.table_xy[1], bottom + kind.height / 2), (s, s, kind.height),
                          math.radians(d.yaw_deg))
            out.append(ob.inflated(margin))
        return out

    def supports(self, d: Detection, others: Sequence[Detection]) -> list[Detection]:
        """The objects ``d`` leans or rests on: lower (their top at least :data:`SUPPORT_GAP` below ``d``'s), their
        footprints touching, their top above ``d``'s bottom. A held object lifts straight up off them
        (``lift_straight``), away from each, so a place move need not avoid them."""
        kind = self.kind_of(d)
        top = self.top_of(d)
        bottom = top - kind.height
        if d.table_xy is None or bottom < SUPPORT_GAP:
            return []
        out = []
        for e in others:
            if e is d or e.table_xy is None:
                continue
            ke = self.kind_of(e)
            reach = kind.footprint_radius + ke.footprint_radius + SUPPORT_GAP
            near = math.hypot(e.table_xy[0] - d.table_xy[0], e.table_xy[1] - d.table_xy[1]) < reach
            if near and bottom - SUPPORT_GAP < self.top_of(e) < top - SUPPORT_GAP:
                out.append(e)
        return out

    def leans_on(self, d: Detection, ob: Obstacle) -> bool:
        """Whether ``ob`` is a container's wall that ``d`` touches or leans over (its footprint within
        :data:`SUPPORT_GAP` of the wall's): lifted straight up, a held object leaves it."""
        if d.table_xy is None or not ob.name.startswith(tuple(f"{c.name} wall" for c in self.containers)):
            return False
        (cx, cy, _), (sx, sy, _) = ob.center, ob.size
        gap = math.hypot(max(abs(d.table_xy[0] - cx) - sx / 2, 0.0), max(abs(d.table_xy[1] - cy) - sy / 2, 0.0))
        return gap < self.kind_of(d).footprint_radius + SUPPORT_GAP

    def wall_obstacles(self) -> list[Obstacle]:
        """The walls of the containers on the table."""
        out = []
        for c in self.containers:
            for i, (center, size) in enumerate(c.walls()):
                out.append(Obstacle(f"{c.name} wall {i}", center, size))
        return out


def plan_size(kind: ObjectKind) -> float:
    """The edge [m] of the square the planner models an object's footprint by: a cube's edge; a round object's
    inscribed square (``d / sqrt 2``: two touching balls' squares never overlap, at any yaw), which the
    planner's inflation of neighbours (10 mm) grows back over the ball's ``0.15 d`` bulge."""
    return kind.size if kind.shape == "cube" else kind.size / math.sqrt(2)


def top_first(dets: Sequence[Detection], top_of: Callable[[Detection], float]) -> list[Detection]:
    """Highest top first (the largest apparent size for its kind: nothing lies on it), then image order."""
    return sorted(dets, key=lambda d: -top_of(d))


def camera_pose_of(calibration: Any, cell: Cell) -> CameraPose | None:
    """The camera pose the calibration implies (its plane: the calibration cubes' top faces), or ``None`` when it
    is not a homography with intrinsics (then heights are not measured: every object rests on the table)."""
    from wsort.calibration.camera_pose import CameraPose
    from wsort.errors import DetectionError

    model = getattr(calibration, "model", None)  # (a stand-in map without one: no pose either)
    if model is None:
        return None
    try:
        return CameraPose.from_homography(model, cell.cube.edge)
    except DetectionError:
        return None


__all__ = ["DROP_CLEARANCE", "ObjectPlanning", "Place", "camera_pose_of", "top_first"]
