"""Collision checking of arm configurations and paths against box obstacles given as data, with coal.

The planner never reads the simulator: the table, the pads, the other cubes (from camera detections,
inflated by a margin) and any extra boxes are passed in as :class:`Obstacle` boxes. The arm is the
URDF's collision geometry (primitive boxes and cylinders) in a Pinocchio geometry model with the fingers
locked at the approach opening, checked on coal distances (through pinocchio's distance queries):

* arm links against every obstacle (the fixed base is not: it stands on the table);
* non-adjacent arm links against each other (parent-child pairs always touch at their joint);
* a carried cube, a box attached to the tool, against obstacles and the links before the wrist;
* the cube being picked (``target``), slightly shrunk, against everything on the arm, fingers included:
  the open fingers straddle it, so touching it means the approach was not vertical enough.

A path is checked by conservative advancement (:meth:`CollisionScene.check_path`): the clearance at one
configuration, divided by a per-joint lever-arm bound on how fast arm points move, says how far along
the path the next check can be; the step never falls below ``CHECK_RESOLUTION``, which obstacle margins
must exceed. A scene remembers its pair groups' distances and recomputes only those that per-body lever
bounds cannot show to be farther than the closest one (:class:`CollisionScene`): the same answers as
computing every pair, for a fraction of the distance queries.

The arm's side (its geometry, lever bounds, the carried box and the pair groups its scenes share) is
:mod:`wsort.motion.arm_collision`. Those queries and the walk run in a distance core: compiled (``_distances.cpp``, coal from C++, built at
install by ``hatch_build.py``) when it can be used, else in Python (:class:`PyDistances`, the reference).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import pinocchio as pin

from wsort.config import Cell
from wsort.motion.arm_collision import ArmCollisionModel, CarriedBox
from wsort.motion.constants import CHECK_RESOLUTION, CUBE_INFLATION, TABLE_MARGIN
from wsort.motion.distance_core import (
    CoreObjects,
    DistanceCore,
    PyDistances,
    ShapeSpec,
    coal_box,
    distance_core,
    shared_shape,
)

DEFAULT_CORE = os.environ.get("WSORT_DISTANCE_CORE", "auto")  # see CollisionScene: auto, compiled or python


@dataclass(frozen=True)
class Obstacle:
    """A box obstacle in the base frame.

    Attributes:
        name: For messages, e.g. ``"cube blue@(0.27, 0.10)"``.
        center: Box centre (x, y, z) [m].
        size: Full edge lengths (sx, sy, sz) [m] along the box's own axes.
        yaw: Rotation about the vertical [rad].
    """

    name: str
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float = 0.0

    def inflated(self, margin: float) -> Obstacle:
        """The same box grown by ``margin`` [m] on every side (negative shrinks)."""
        return replace(self, size=tuple(max(s + 2 * margin, 1e-6) for s in self.size))  # type: ignore[arg-type]

    def T_box_to_base(self) -> np.ndarray:
        """Pose of the box centre, shape (4, 4)."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:3, 3] = self.center
        return T


def cube_obstacle(name: str, x: float, y: float, yaw: float, edge: float, margin: float = CUBE_INFLATION,
                  z_bottom: float = 0.0) -> Obstacle:
    """A cube of ``edge`` [m] standing at (x, y) [m] with ``yaw`` [rad], inflated by ``margin`` [m]."""
    return Obstacle(name, (x, y, z_bottom + edge / 2), (edge, edge, edge), yaw).inflated(margin)


def cell_obstacles(cell: Cell, margin: float = TABLE_MARGIN) -> list[Obstacle]:
    """The table and the pads of ``cell`` as obstacles, grown by ``margin`` [m]."""
    t = cell.table
    out = [Obstacle("table", (*t.center, -cell.table_thickness / 2), (*t.size, cell.table_thickness)).inflated(margin)]
    for name, pad in cell.pads.items():
        out.append(Obstacle(f"pad {name}", (*pad.area.center, cell.pad_thickness / 2),
                            (*pad.area.size, cell.pad_thickness)).inflated(margin))
    return out


@dataclass(frozen=True)
class Contact:
    """The first colliding pair found: names of the two bodies."""

    a: str
    b: str

    def __str__(self) -> str:
        return f"{self.a} hits {self.b}"


@dataclass(frozen=True)
class PathCheck:
    """Outcome of checking a path.

    Attributes:
        contact: The first colliding pair, or ``None`` when the path is free.
        s: Path position [rad] of the first collision (the path's end when free).
        evaluations: Distance queries made.
        min_clearance: Smallest clearance met [m] (negative: penetration; ``-inf`` when a hint found it).
    """

    contact: Contact | None
    s: float
    evaluations: int
    min_clearance: float

    @property
    def free(self) -> bool:
        return self.contact is None


class CollisionScene:
    """The arm among given obstacles, optionally carrying a box and approaching a target cube.

    Pairs have one moving body (arm or carried box against an obstacle or the target) or two (arm
    self-collision, carried box against the arm); their clearances allow different steps along a path
    (see :meth:`clearance`). The pairs are kept in small groups: per obstacle, the bodies on the tool
    joint apart from the others; arm self-collision pairs by the joints of their two bodies; the carried
    box against the arm.

    A group remembers its least distance and the configuration where it was computed. Between two
    configurations ``q'`` and ``q`` no point of a body moves more than ``sum_j lever_j |q_j - q'_j|``
    relative to the other body of its pair (per-body lever bounds, :func:`relative_levers`), so the
    group's least distance at ``q`` is at least the remembered one minus that bound. (A remembered value
    may also be a lower bound of the group's least distance, e.g. the least over several groups: the
    argument still holds.) A query computes the groups in order of these lower bounds and stops when the
    next one cannot be below the least distance found: it returns the same minimum (and closest pair) as
    computing every pair. A remembered penetration gives no bound (the argument is made for separated
    bodies): its group is recomputed.

    The queries run in a distance core: the compiled one (``wsort.motion._distances``, built with the
    package) when it is importable, was built against the coal that is loaded, and the geometry is coal
    primitives; else the Python one, :class:`PyDistances`, on pinocchio's distance queries. Both are the
    same algorithm on the same coal distances (tests compare them with every pair computed).

    Args:
        arm: The arm's collision model.
        obstacles: Boxes to avoid (already inflated as wanted).
        carried: A box attached to the tool, or ``None``.
        target: The cube being picked, checked against everything on the arm, fingers included; pass it
            slightly shrunk (e.g. ``cube_obstacle(..., margin=-TARGET_SHRINK)``). ``None`` when not picking.
        core: ``"auto"`` (the compiled core when it can be used, else Python; the default comes from the
            ``WSORT_DISTANCE_CORE`` environment variable), ``"compiled"`` (an error when it cannot be used)
            or ``"python"``.
    """

    def __init__(self, arm: ArmCollisionModel, obstacles: Sequence[Obstacle], carried: CarriedBox | None = None,
                 target: Obstacle | None = None, core: str | None = None) -> None:
        self.arm = arm
        part = arm.scene_part(carried)
        boxes = list(obstacles) + ([target] if target is not None else [])
        # the pair groups depend on the boxes' count and on which of them is the target only: shared by scenes
        layout = arm.scene_layout(carried, len(boxes), tuple(k for k, ob in enumerate(boxes) if ob is target))
        self._layout = layout
        self._boxes = boxes
        self._part = part
        self._names = part.names + [ob.name for ob in boxes]
        self._masks = layout.masks
        self._group_of = layout.group_of
        self._geom_model: pin.GeometryModel | None = None
        placed = [_box_core(ob) for ob in boxes]
        objects = CoreObjects(layout.parents, np.concatenate([part.placements, np.array([p for p, _ in placed]
                                                                                        ).reshape(-1, 4, 4)]),
                              part.shapes + [shape for _, shape in placed], layout.first, layout.second)
        self._core: DistanceCore = distance_core(arm, self._model, objects, layout.masks, layout.group_of,
                                                 layout.share, layout.lever, layout.n_env,
                                                 core if core is not None else DEFAULT_CORE)
        self.obstacles = tuple(obstacles)
        self.target = target
        self.carried = carried

    @property
    def _geom(self) -> pin.GeometryModel:
        """The scene's pinocchio geometry model (the arm's objects, the carried box, then the boxes; the pairs of
        every group), built when first asked: the Python core needs it, the compiled one does not."""
        return self._model()

    def _model(self) -> pin.GeometryModel:
        if self._geom_model is None:
            gm = self._part.model.copy()
            for ob in self._boxes:
                gm.addGeometryObject(_obstacle_object(ob))
            gm.setCollisionPairs(self._layout.pair_matrix)  # every pair, in the order (lo, hi) row-major
            self._geom_model = gm
        return self._geom_model

    @property
    def core(self) -> str:
        """The distance core in use: ``"compiled"`` or ``"python"``."""
        return "python" if isinstance(self._core, PyDistances) else "compiled"

    def in_collision(self, q: np.ndarray) -> bool:
        """True when configuration ``q`` [rad], shape (n,), collides (some pair's distance is <= 0)."""
        return bool(self._core.in_collision(np.asarray(q, dtype=float)))

    def contact(self, q: np.ndarray) -> Contact | None:
        """The closest penetrating pair at ``q`` (a pair with an obstacle first, then arm self-contact),
        or ``None``.

        Decided on coal distances, not on coal's boolean collision query: with this pinocchio/coal build
        ``computeCollisions`` missed a 1.5 mm penetration of the carried cube into a neighbour that the
        distance query (and ``coal.collide`` itself) reported.
        """
        k = int(self._core.contact(np.asarray(q, dtype=float)))
        if k < 0:
            return None
        layout = self._layout
        return Contact(_pretty(self._names[layout.first[k]]), _pretty(self._names[layout.second[k]]))

    def clearance(self, q: np.ndarray) -> float:
        """Step clearance [m] at ``q``: min(obstacle clearance, self clearance / 2).

        Any motion from ``q`` during which no point of the arm moves more than this is collision-free:
        an obstacle is still, two arm bodies may both move (hence the half).
        """
        return float(self._core.clearance(np.asarray(q, dtype=float)))

    def check_path(self, path: Callable[[np.ndarray], np.ndarray], s_end: float,
                   floor: float = CHECK_RESOLUTION, hints: Sequence[float] = ()) -> PathCheck:
        """Check ``path(s)``, s in [0, s_end] [rad], by conservative advancement.

        At a configuration with clearance ``d`` (see :meth:`clearance`) the path is free as far as the
        motion bound ``sum_j lever_j |dq_j|`` stays below ``d``; the next check is made there. The bound
        is accumulated on a fine grid of the path (2 mrad of joint-space arc per step), and the step is at
        least ``floor`` [m], which is then the resolution of the check where clearances are smaller than
        it (obstacle margins must exceed it). The second half is walked first, backwards from the goal: a
        move's contacts are mostly near its goal (a cube placed beside others, a grasp between neighbours),
        and a colliding path is then given up sooner; a free path costs the same either way. A path that
        leaves a joint's position range on the grid is reported like a contact (``joint <name> hits its
        position limit``).
        ``hints``: path positions probed first (where a similar path collided); they only add queries.
        """
        n_probe = 0
        if len(hints):
            s_probe = np.clip(np.asarray(hints, dtype=float), 0.0, s_end)
            for s_i, q in zip(s_probe, path(s_probe), strict=True):
                n_probe += 1
                if self._core.in_collision(q):
                    c = self.contact(q)
                    return PathCheck(c if c is not None else Contact("?", "?"), float(s_i), n_probe, -math.inf)
        fine = max(8, int(math.ceil(s_end / 0.002)))
        ss = np.linspace(0.0, s_end, fine + 1)
        qs = path(ss)
        arm = self.arm
        # a profile between two states can overshoot a joint's range: no robot can follow it (the per-joint least
        # and greatest first: most paths stay inside, and the element-wise test is only made for those that leave)
        if (qs.min(axis=0) < arm.lower_tol).any() or (qs.max(axis=0) > arm.upper_tol).any():
            outside = (qs < arm.lower_tol) | (qs > arm.upper_tol)
            k, j = np.argwhere(outside)[0]
            return PathCheck(Contact(f"joint {arm.model.names[int(j) + 1]}", "its position limit"), float(ss[k]),
                             n_probe, -math.inf)
        cum = np.empty(len(qs))  # [m] the motion bound accumulated from the start, 0 at s = 0
        cum[0] = 0.0
        np.cumsum(np.abs(np.diff(qs, axis=0)) @ arm.lever, out=cum[1:])
        i, n_eval, lowest = self._core.walk(np.ascontiguousarray(qs), cum, float(floor))
        if i < 0:
            return PathCheck(None, float(s_end), n_probe + n_eval, lowest)
        c = self.contact(qs[i])
        return PathCheck(c if c is not None else Contact("?", "?"), float(ss[i]), n_probe + n_eval, lowest)

    def first_collision(self, configurations: np.ndarray) -> tuple[int, Contact] | None:
        """Index and contact of the first colliding configuration of shape (K, n), or ``None``."""
        for k, q in enumerate(configurations):
            c = self.contact(q)
            if c is not None:
                return k, c
        return None


@lru_cache(maxsize=1024)
def _box_core(ob: Obstacle) -> tuple[np.ndarray, ShapeSpec | object]:
    """The box's pose, shape (4, 4), and its shape for the compiled core, built once (cached: scenes share their
    obstacles, the table and the pads every one)."""
    T = ob.T_box_to_base()
    T.setflags(write=False)
    return T, shared_shape(("box", *ob.size))


@lru_cache(maxsize=256)
def _obstacle_object(ob: Obstacle) -> pin.GeometryObject:
    """The obstacle as a geometry object fixed in the base frame (cached: scenes share their obstacles;
    a model adds a copy of it, sharing the immutable box)."""
    return pin.GeometryObject(ob.name, 0, pin.SE3(ob.T_box_to_base()), coal_box(ob.size))


def _pretty(name: str) -> str:
    return name[:-2] if name.endswith("_0") or name.endswith("_1") else name
