"""The arm's side of collision checking: its collision geometry, the lever bounds on how fast its bodies move,
the box it may carry, and the pair groups every scene of it shares.

:class:`ArmCollisionModel` is built once per robot (:func:`arm_collision_model`): the URDF's collision geometry
in a Pinocchio geometry model, the tool's joints locked where it approaches an object, with per-joint lever bounds
(the distance from a joint's axis to anything it moves). What a :class:`~wsort.motion.collision.CollisionScene`
needs of it is built once per carried box (:class:`ArmPart`: its objects and self-collision groups) and per number
of boxes and target (:class:`SceneLayout`: every pair group, its share of the step and its lever bound), so a scene
only places its obstacles. The obstacles, the scene and its path check are in :mod:`wsort.motion.collision`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from wsort.motion.constants import CARRIED_SHRINK
from wsort.motion.distance_core import ShapeSpec, coal_box, core_shape, relative_levers, shape_spec
from wsort.robots.model import build_models
from wsort.robots.spec import RobotSpec

LAYOUT_CACHE_SIZE = 256  # pair layouts an arm keeps (per carried box, box count and target index; see scene_layout)
JOINT_LIMIT_TOL = 1e-6  # [rad] a checked path may pass a joint's position limit by this much (rounding)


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
        self._parts: dict[CarriedBox | None, ArmPart] = {}
        self._layouts: dict[tuple[CarriedBox | None, int, tuple[int, ...]], SceneLayout] = {}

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

    def scene_part(self, carried: CarriedBox | None) -> ArmPart:
        """The arm's share of a :class:`CollisionScene` carrying ``carried`` (cached per box)."""
        if carried not in self._parts:
            self._parts[carried] = ArmPart.build(self, carried)
        return self._parts[carried]

    def scene_layout(self, carried: CarriedBox | None, n_boxes: int, targets: tuple[int, ...]) -> SceneLayout:
        """The pair groups of a :class:`CollisionScene` carrying ``carried`` among ``n_boxes`` boxes, those at
        ``targets`` (indices) being the target (cached: they depend on nothing else, and building them was most
        of a scene's construction)."""
        key = (carried, n_boxes, targets)
        layout = self._layouts.get(key)
        if layout is None:
            if len(self._layouts) >= LAYOUT_CACHE_SIZE:  # a bound on the memory, never reached by planning
                self._layouts.clear()
            layout = self._layouts[key] = SceneLayout.build(self.scene_part(carried), self.nq, n_boxes, targets)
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
class ArmPart:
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
    def build(arm: ArmCollisionModel, carried: CarriedBox | None) -> ArmPart:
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
                                                                 coal_box(carried.size)))
            parents.append(arm.tool_joint)
            near = (arm.tool_joint, arm.model.parents[arm.tool_joint])  # the gripper and wrist hold it
            groups.append([(i, carried_id) for i in moving if parents[i] not in near]
                          + [(i, carried_id) for i in range(arm.n_arm_geoms) if parents[i] == 0])
        levers = np.array([arm.object_lever(obj) for obj in gm.geometryObjects]).reshape(len(parents), arm.nq)
        moves = np.array([arm.moved_by[p] for p in parents]).reshape(len(parents), arm.nq)
        objs = gm.geometryObjects
        return ArmPart(gm, carried_id, [i for i in moving if parents[i] != arm.tool_joint],
                        [i for i in moving if parents[i] == arm.tool_joint], [g for g in groups if g], levers, moves,
                        np.array(parents, dtype=int), np.array([o.placement.homogeneous for o in objs]),
                        [core_shape(shape_spec(o.geometry)) for o in objs], [o.name for o in objs])


@dataclass(frozen=True)
class SceneLayout:
    """The pair groups of every scene of one arm part (:class:`ArmPart`) among a number of boxes: they depend on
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
    def build(part: ArmPart, nq: int, n_boxes: int, targets: tuple[int, ...]) -> SceneLayout:
        """Groups of pairs: per box, the bodies on the tool joint (the fastest, and the nearest at a grasp or a
        release) apart from the others (a target box is not paired with the carried one); then the arm's
        self-collision groups (see :class:`ArmPart`)."""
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
        out = SceneLayout(masks, np.any(masks, axis=0), group[in_model].tolist(), lo[in_model], hi[in_model], share,
                      np.ascontiguousarray(lever), n_env, np.concatenate([part.parents, np.zeros(n_boxes, dtype=int)]))
        for a in (out.masks, out.pair_matrix, out.first, out.second, out.share, out.lever, out.parents):
            a.setflags(write=False)  # shared by every scene of the layout
        return out


@cache
def arm_collision_model(robot: RobotSpec) -> ArmCollisionModel:
    """A cached model per robot."""
    return ArmCollisionModel(robot)


__all__ = ["JOINT_LIMIT_TOL", "ArmCollisionModel", "ArmPart", "CarriedBox", "SceneLayout", "arm_collision_model",
           "carried_cube"]
