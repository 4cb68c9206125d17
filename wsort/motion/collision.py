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

Those queries and the walk run in a distance core: compiled (``_distances.cpp``, coal from C++, built at
install by ``hatch_build.py``) when it can be used, else in Python (:class:`PyDistances`, the reference).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import cache, lru_cache

import coal
import numpy as np
import pinocchio as pin

from wsort.config import Cell
from wsort.motion.constants import CARRIED_SHRINK, CHECK_RESOLUTION, CUBE_INFLATION, TABLE_MARGIN
from wsort.motion.distance_core import (
    CoreObjects,
    DistanceCore,
    PyDistances,
    ShapeSpec,
    core_shape,
    distance_core,
    relative_levers,
    shape_spec,
    shared_shape,
)
from wsort.robots.model import build_models
from wsort.robots.spec import RobotSpec

LAYOUT_CACHE_SIZE = 256  # pair layouts an arm keeps (per carried box, box count and target index; see scene_layout)
JOINT_LIMIT_TOL = 1e-6  # [rad] a checked path may pass a joint's position limit by this much (rounding)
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
class CarriedBox:
    """A box held by the tool, centred ``offset`` [m] along the tool's approach axis from the tool frame.

    Attributes:
        size: Edge lengths [m], along the tool frame's x, y, z axes.
        offset: Centre along the approach axis [m] (positive: below the tool when it points down).
    """

    size: tuple[float, float, float]
    offset: float


def carried_cube(edge: float, grasp_height: float, shrink: float = CARRIED_SHRINK) -> CarriedBox:
    """The held cube: held with the tool frame at ``grasp_height`` [m] above the table, its centre at edge / 2."""
    e = edge - 2 * shrink
    return CarriedBox((e, e, e), grasp_height - edge / 2)


# ---------------------------------------------------------------------------- the arm


class ArmCollisionModel:
    """The arm's Pinocchio model and collision geometry (:func:`wsort.robots.model.build_models`), the tool's
    joints locked where it approaches an object (a gripper open)."""

    def __init__(self, robot: RobotSpec) -> None:
        self.model, geom = build_models(robot, robot.tool.lock_positions(), geometry=True)
        assert geom is not None
        self.geom: pin.GeometryModel = geom
        self.data = self.model.createData()
        self.approach = robot.approach  # the tool's approach axis in the tool frame, shape (3,)
        self.reach = robot.tool.reach  # [m] how far past the tool frame the tool or a held object reaches
        self._ignored = {frozenset(pair) for pair in robot.file.self_collision_ignore}
        self.nq = self.model.nq
        self.n_arm_geoms = len(self.geom.geometryObjects)
        tool = self.model.getFrameId(robot.tool_frame)
        self.tool_joint = self.model.frames[tool].parentJoint
        self.M_tool_to_joint: pin.SE3 = self.model.frames[tool].placement
        self.self_pairs = self._self_pairs()
        self.lower = self.model.lowerPositionLimit.copy()  # [rad]
        self.upper = self.model.upperPositionLimit.copy()  # [rad]
        self.lower_tol = self.lower - JOINT_LIMIT_TOL  # [rad] the least position a checked path may take
        self.upper_tol = self.upper + JOINT_LIMIT_TOL  # [rad] the greatest
        revolute = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
        if self.nq != self.model.njoints - 1 or any(self.model.joints[j].shortname() not in revolute
                                                    for j in range(1, self.model.njoints)):
            raise ValueError("the lever bounds assume revolute joints with one coordinate each (q index = joint - 1)")
        self._chains = [list(self.model.supports[j]) for j in range(self.model.njoints)]  # root .. joint
        self._hops = [float(np.linalg.norm(self.model.jointPlacements[j].translation))
                      for j in range(self.model.njoints)]  # [m] from the parent joint's origin
        # per joint index: which coordinates move a body on that joint (the joints supporting it), (nq,)
        self.moved_by = [np.isin(np.arange(1, self.model.njoints), chain) for chain in self._chains]
        # the chain for the compiled distance core: per joint, its placement in its parent, shape (njoints, 4, 4),
        # and its rotation axis in its own frame, shape (njoints, 3) (zero for the universe, joint 0)
        self.joint_parents = np.array(self.model.parents, dtype=int)
        self.joint_placements = np.array([M.homogeneous for M in self.model.jointPlacements])
        unit = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}
        self.joint_axes = np.array([(0.0, 0.0, 0.0)] + [
            unit.get(self.model.joints[j].shortname()) or tuple(self.model.joints[j].extract().axis)
            for j in range(1, self.model.njoints)])
        self.lever = self._levers(robot)
        self._parts: dict[CarriedBox | None, _ArmPart] = {}
        self._layouts: dict[tuple[CarriedBox | None, int, tuple[int, ...]], _Layout] = {}

    def _self_pairs(self) -> list[tuple[int, int]]:
        """Pairs of arm objects to check: not on one joint, not on a parent and its child joint, and not a pair
        of links robot.yaml's ``self_collision_ignore`` lists."""
        parents = self.model.parents
        objs = self.geom.geometryObjects
        link = [self.model.frames[o.parentFrame].name for o in objs]
        pairs = []
        for i in range(len(objs)):
            for j in range(i + 1, len(objs)):
                a, b = objs[i].parentJoint, objs[j].parentJoint
                if a == b or parents[a] == b or parents[b] == a or frozenset((link[i], link[j])) in self._ignored:
                    continue
                pairs.append((i, j))
        return pairs

    def scene_part(self, carried: CarriedBox | None) -> _ArmPart:
        """The arm's share of a :class:`CollisionScene` carrying ``carried`` (cached per box)."""
        if carried not in self._parts:
            self._parts[carried] = _ArmPart.build(self, carried)
        return self._parts[carried]

    def scene_layout(self, carried: CarriedBox | None, n_boxes: int, targets: tuple[int, ...]) -> _Layout:
        """The pair groups of a :class:`CollisionScene` carrying ``carried`` among ``n_boxes`` boxes, those at
        ``targets`` (indices) being the target (cached: they depend on nothing else, and building them was most
        of a scene's construction)."""
        key = (carried, n_boxes, targets)
        layout = self._layouts.get(key)
        if layout is None:
            if len(self._layouts) >= LAYOUT_CACHE_SIZE:  # a bound on the memory, never reached by planning
                self._layouts.clear()
            layout = self._layouts[key] = _Layout.build(self.scene_part(carried), self.nq, n_boxes, targets)
        return layout

    def object_lever(self, obj: pin.GeometryObject) -> np.ndarray:
        """Per joint, a bound [m] on the distance from the joint's axis to any point of ``obj`` (placed on
        one of this model's joints), shape (nq,); zero for the joints that do not move it.

        The distance from a revolute joint's axis is at most the distance from its origin (on the axis):
        the distances between consecutive joint origins down to the object's joint (fixed by the joint
        placements), plus the farthest corner of the object's local bounding box from its joint's origin.
        """
        out = np.zeros(self.nq)
        if obj.parentJoint == 0:
            return out
        obj.geometry.computeLocalAABB()
        lo, hi = obj.geometry.aabb_local.min_, obj.geometry.aabb_local.max_
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        M = obj.placement
        reach = float(np.max(np.linalg.norm(corners @ M.rotation.T + M.translation, axis=1)))
        chain = self._chains[obj.parentJoint]
        for i, j in enumerate(chain[1:], start=1):
            out[j - 1] = sum(self._hops[k] for k in chain[i + 1:]) + reach
        return out

    def _levers(self, robot: RobotSpec) -> np.ndarray:
        """Per joint, a bound [m] on the distance from its axis to any point it moves.

        The sum of the distances between the origins of the joints after it, plus the tool offset and the
        tool's ``reach`` (a straight chain is the longest it can be).
        """
        q = pin.neutral(self.model)
        pin.forwardKinematics(self.model, self.data, q)
        origins = [self.data.oMi[j].translation.copy() for j in range(1, self.model.njoints)]
        hops = [float(np.linalg.norm(origins[k + 1] - origins[k])) for k in range(len(origins) - 1)]
        tool_hop = float(np.linalg.norm(self.M_tool_to_joint.translation))
        return np.array([sum(hops[j:]) + tool_hop + self.reach for j in range(len(origins))])


@dataclass(frozen=True)
class _ArmPart:
    """What every scene of one arm and carried box shares.

    Attributes:
        model: Geometry model of the arm's objects, then the carried box (if any); no pairs.
        carried_id: Index of the carried box, or ``None``.
        off_tool: Moving objects not on the tool joint (paired with each obstacle).
        on_tool: Objects on the tool joint, carried box excluded (paired with each obstacle).
        self_groups: Self-collision pair groups: arm links by the joints of their two bodies, then the
            carried box against the arm.
        levers: Per object and joint, :meth:`ArmCollisionModel.object_lever` [m], shape (n_objects, nq).
        moves: Per object and joint, whether the joint moves the object, shape (n_objects, nq).
        parents: Per object, its joint, shape (n_objects,).
        placements: Per object, its pose in its joint's frame, shape (n_objects, 4, 4).
        shapes: Per object, its shape for the compiled distance core (:func:`core_shape`; ``None``: a shape it
            does not know).
        names: Per object, its name.
    """

    model: pin.GeometryModel
    carried_id: int | None
    off_tool: list[int]
    on_tool: list[int]
    self_groups: list[list[tuple[int, int]]]
    levers: np.ndarray
    moves: np.ndarray
    parents: np.ndarray
    placements: np.ndarray
    shapes: list[ShapeSpec | object | None]
    names: list[str]

    @staticmethod
    def build(arm: ArmCollisionModel, carried: CarriedBox | None) -> _ArmPart:
        gm = pin.GeometryModel()
        for obj in arm.geom.geometryObjects:
            gm.addGeometryObject(pin.GeometryObject(obj))
        parents = [obj.parentJoint for obj in gm.geometryObjects]
        moving = [i for i in range(arm.n_arm_geoms) if parents[i] != 0]
        by_joints: dict[tuple[int, int], list[tuple[int, int]]] = {}  # arm self pairs, by their two joints
        for a, b in arm.self_pairs:
            by_joints.setdefault((parents[a], parents[b]), []).append((a, b))
        groups = list(by_joints.values())
        carried_id = None
        if carried is not None:
            M = arm.M_tool_to_joint * pin.SE3(np.eye(3), carried.offset * arm.approach)
            carried_id = gm.addGeometryObject(pin.GeometryObject("carried cube", arm.tool_joint, M,
                                                                 _box(carried.size)))
            parents.append(arm.tool_joint)
            near = (arm.tool_joint, arm.model.parents[arm.tool_joint])  # the gripper and wrist hold it
            groups.append([(i, carried_id) for i in moving if parents[i] not in near]
                          + [(i, carried_id) for i in range(arm.n_arm_geoms) if parents[i] == 0])
        levers = np.array([arm.object_lever(obj) for obj in gm.geometryObjects]).reshape(len(parents), arm.nq)
        moves = np.array([arm.moved_by[p] for p in parents]).reshape(len(parents), arm.nq)
        objs = gm.geometryObjects
        return _ArmPart(gm, carried_id, [i for i in moving if parents[i] != arm.tool_joint],
                        [i for i in moving if parents[i] == arm.tool_joint], [g for g in groups if g], levers, moves,
                        np.array(parents, dtype=int), np.array([o.placement.homogeneous for o in objs]),
                        [core_shape(shape_spec(o.geometry)) for o in objs], [o.name for o in objs])


@dataclass(frozen=True)
class _Layout:
    """The pair groups of every scene of one arm part (:class:`_ArmPart`) among a number of boxes: they depend on
    the part, the boxes' count and which of them is the target, not on where the boxes are or how large.

    Object indices: the part's objects, then the boxes in order. Pairs are in the model's order ((first,
    second) row-major, as ``GeometryModel.setCollisionPairs`` makes them).

    Attributes:
        masks: Per group, its pairs, shape (n_groups, n_objects, n_objects).
        pair_matrix: Every pair (any group's), shape (n_objects, n_objects).
        group_of: Per pair, its group.
        first, second: Per pair, its two objects, shape (n_pairs,) each.
        share: Per group, the factor of its step clearance (1 with an obstacle, 0.5 between two moving bodies).
        lever: Per group and joint, the bound [m per rad] on how fast its step clearance changes, shape
            (n_groups, nq).
        n_env: The groups with a box come first: how many.
        parents: Per object, its joint (0 for a box), shape (n_objects,).
    """

    masks: np.ndarray
    pair_matrix: np.ndarray
    group_of: list[int]
    first: np.ndarray
    second: np.ndarray
    share: np.ndarray
    lever: np.ndarray
    n_env: int
    parents: np.ndarray

    @staticmethod
    def build(part: _ArmPart, nq: int, n_boxes: int, targets: tuple[int, ...]) -> _Layout:
        """Groups of pairs: per box, the bodies on the tool joint (the fastest, and the nearest at a grasp or a
        release) apart from the others (a target box is not paired with the carried one); then the arm's
        self-collision groups (see :class:`_ArmPart`)."""
        n_part = len(part.parents)
        groups: list[tuple[list[tuple[int, int]], float]] = []
        for k in range(n_boxes):
            oid = n_part + k
            on_tool = part.on_tool + ([part.carried_id] if part.carried_id is not None and k not in targets else [])
            groups += [([(i, oid) for i in part.off_tool], 1.0), ([(i, oid) for i in on_tool], 1.0)]
        groups = [g for g in groups if g[0]]
        n_env = len(groups)
        groups += [(pairs, 0.5) for pairs in part.self_groups]
        pairs = [p for g, _ in groups for p in g]
        first, second = (np.array(pairs, dtype=int).reshape(-1, 2).T if pairs else (np.zeros(0, int),) * 2)
        lo, hi = np.minimum(first, second), np.maximum(first, second)
        sizes = [len(g) for g, _ in groups]
        group = np.repeat(np.arange(len(groups)), sizes)
        n_objects = n_part + n_boxes
        masks = np.zeros((len(groups), n_objects, n_objects), dtype=bool)  # per group: its pairs
        masks[group, lo, hi] = True
        in_model = np.lexsort((hi, lo))  # the pairs in the model's order
        share = np.array([share for _, share in groups])  # step clearance = share * distance
        # per group, the bound [m per rad] on how fast its step clearance changes: the largest of its pairs'
        levers = np.zeros((n_objects, nq))  # per object and joint [m]: see ArmCollisionModel.object_lever
        levers[:len(part.levers)] = part.levers
        moves = np.zeros((n_objects, nq), dtype=bool)  # (object, joint): the joint moves the object
        moves[:len(part.moves)] = part.moves
        if pairs:
            rel = relative_levers(levers, moves, pairs)
            starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
            lever = share[:, None] * np.maximum.reduceat(rel, starts, axis=0)
        else:
            lever = np.zeros((0, nq))
        out = _Layout(masks, np.any(masks, axis=0), group[in_model].tolist(), lo[in_model], hi[in_model], share,
                      np.ascontiguousarray(lever), n_env, np.concatenate([part.parents, np.zeros(n_boxes, dtype=int)]))
        for a in (out.masks, out.pair_matrix, out.first, out.second, out.share, out.lever, out.parents):
            a.setflags(write=False)  # shared by every scene of the layout
        return out


@cache
def arm_collision_model(robot: RobotSpec) -> ArmCollisionModel:
    """A cached model per robot."""
    return ArmCollisionModel(robot)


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
    return pin.GeometryObject(ob.name, 0, pin.SE3(ob.T_box_to_base()), _box(ob.size))


def _box(size: Sequence[float]) -> coal.Box:
    """A coal box with its bounding box computed (coal's collision pre-filter uses it; a box built from
    Python without it can be missed by ``computeCollisions`` while ``computeDistances`` sees it)."""
    b = coal.Box(*size)
    b.computeLocalAABB()
    return b


def _pretty(name: str) -> str:
    return name[:-2] if name.endswith("_0") or name.endswith("_1") else name
