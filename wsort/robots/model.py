"""Building a robot's Pinocchio models from its folder: base placed in the cell frame, tool joints locked.

Every model of wsort comes from here, so kinematics and collision checking agree on the same frames:

* the URDF is parsed (``package://`` meshes resolved against the robot's folder and, for a model PyBullet
  ships, pybullet_data's);
* the base is placed where robot.yaml's ``base`` says, so the model's world frame is the cell frame;
* a camera mounted on a link (robot.yaml ``cameras: {wrist: {parent, xyz, rpy}}``) becomes a frame;
* every movable joint that is not an arm joint (the fingers) is locked at the position given, so the
  configuration ``q`` holds the arm joints only, in robot.yaml's order;
* robot.yaml's ``limits.position`` narrows the URDF's position limits (a maker's published range);
* a collision mesh becomes its convex hull (:func:`meshes_as_hulls`).
"""

from __future__ import annotations

from collections.abc import Mapping

import coal
import numpy as np
import pinocchio as pin

from wsort.errors import ConfigError
from wsort.robots.spec import RobotSpec

CAMERA_FRAME = "wsort_wrist_camera"  # name of a camera frame added from a mount on a link


def meshes_as_hulls(geom: pin.GeometryModel) -> None:
    """Replace every triangle mesh of ``geom`` by its convex hull (qhull, through coal), in place.

    A hull contains its mesh, so a check against it is conservative; for the convex collision meshes that robot
    models ship (the Panda's, from pybullet_data) it is the mesh, and PyBullet too collides a URDF's mesh as its
    convex hull. Its distance queries are GJK on a convex shape, which the compiled distance core also answers,
    instead of a walk over a triangle tree: the Panda planned ~0.9 s a pick with its meshes as meshes.
    """
    for obj in geom.geometryObjects:
        mesh = obj.geometry
        if isinstance(mesh, coal.BVHModelBase):
            mesh.buildConvexHull(True, "Qt")
            hull = mesh.convex
            hull.computeLocalAABB()
            obj.geometry = hull


def _rpy_matrix(rpy: tuple[float, float, float]) -> np.ndarray:
    return np.asarray(pin.rpy.rpyToMatrix(*rpy))


def camera_frame_name(robot: RobotSpec) -> str:
    """The model frame of the wrist camera (its optical frame)."""
    mount = robot.wrist_camera
    return mount.frame if mount.frame is not None else CAMERA_FRAME


def build_models(robot: RobotSpec, lock: Mapping[str, float] | None = None, geometry: bool = False
                 ) -> tuple[pin.Model, pin.GeometryModel | None]:
    """The arm's model (and its collision geometry), base placed, non-arm joints locked.

    Args:
        robot: The robot.
        lock: Positions of the locked joints [m or rad] by name; others are locked at their neutral value.
        geometry: Also build the collision geometry model.

    Raises:
        ConfigError: The URDF's joints or frames do not match robot.yaml.
    """
    yaml_path = robot.folder / "robot.yaml"
    full = pin.buildModelFromUrdf(str(robot.urdf))
    geom = None
    if geometry:
        geom = pin.buildGeomFromUrdf(full, str(robot.urdf), pin.GeometryType.COLLISION,
                                     package_dirs=[str(d) for d in robot.package_dirs])
        meshes_as_hulls(geom)
    T = pin.SE3(robot.T_base_to_cell())
    for j in range(1, full.njoints):
        if full.parents[j] == 0:
            full.jointPlacements[j] = T * full.jointPlacements[j]
    for f in full.frames:
        if f.parentJoint == 0 and f.name != "universe":
            f.placement = T * f.placement
    if geom is not None:
        for obj in geom.geometryObjects:
            if obj.parentJoint == 0:
                obj.placement = T * obj.placement
    tm = robot.file.tool_mount
    if tm is not None:
        if not full.existFrame(tm.parent):
            raise ConfigError(yaml_path, "tool_mount.parent", f"no link {tm.parent!r} in {robot.urdf.name}")
        parent = full.getFrameId(tm.parent)
        pf = full.frames[parent]
        M = pf.placement * pin.SE3(_rpy_matrix(tm.rpy), np.array(tm.xyz))
        full.addFrame(pin.Frame(robot.tool_frame, pf.parentJoint, parent, M, pin.FrameType.OP_FRAME))
    mount = robot.wrist_camera
    if mount.parent is not None:
        if not full.existFrame(mount.parent):
            raise ConfigError(yaml_path, "cameras.wrist.parent", f"no link {mount.parent!r} in {robot.urdf.name}")
        parent = full.getFrameId(mount.parent)
        pf = full.frames[parent]
        M = pf.placement * pin.SE3(_rpy_matrix(mount.rpy), np.array(mount.xyz))
        full.addFrame(pin.Frame(CAMERA_FRAME, pf.parentJoint, parent, M, pin.FrameType.OP_FRAME))
    names = [full.names[j] for j in range(1, full.njoints)]
    missing = [n for n in robot.arm_joints if n not in names]
    if missing:
        raise ConfigError(yaml_path, "arm_joints", f"{', '.join(missing)} not in {robot.urdf.name} (joints: {', '.join(names)})")
    lock = dict(lock or {})
    q_ref = pin.neutral(full)
    locked = []
    for name in names:
        if name in robot.arm_joints:
            continue
        jid = full.getJointId(name)
        if name in lock:
            q_ref[full.joints[jid].idx_q] = lock[name]
        locked.append(jid)
    if geom is not None:
        model, geoms = pin.buildReducedModel(full, [geom], locked, q_ref)
        geom = geoms[0]
    else:
        model = pin.buildReducedModel(full, locked, q_ref)
    order = [model.names[j] for j in range(1, model.njoints)]
    if order != list(robot.arm_joints):
        raise ConfigError(yaml_path, "arm_joints", f"expected the URDF's order {order}, got {list(robot.arm_joints)}")
    pos = robot.file.limits.position
    if pos is not None:  # robot.yaml's position limits, within the URDF's
        lo, hi = np.array([p[0] for p in pos]), np.array([p[1] for p in pos])
        model.lowerPositionLimit = np.maximum(model.lowerPositionLimit, lo)
        model.upperPositionLimit = np.minimum(model.upperPositionLimit, hi)
    for key, frame in (("tool_frame", robot.tool_frame), ("cameras.wrist.frame", camera_frame_name(robot))):
        if not model.existFrame(frame):
            raise ConfigError(yaml_path, key, f"no frame {frame!r} in {robot.urdf.name}")
    return model, geom


__all__ = ["CAMERA_FRAME", "build_models", "camera_frame_name"]
