"""Forward and inverse kinematics of the arm, with Pinocchio.

The model comes from :func:`wsort.robots.model.build_models`: the robot's URDF with its base placed in the
cell frame and the tool's joints locked (they do not move the tool frame), so configurations ``q`` are the
arm joints only, shape ``(n,)``, in rad, in the order of robot.yaml's ``arm_joints``. Transforms are 4x4
homogeneous matrices named ``T_<frame>_to_<frame>``; ``cell`` is the world frame (table top z = 0).

A *top-down* tool pose has the tool's approach axis (robot.yaml ``approach_axis``) pointing straight down and
its reference axis (``reference_axis``) horizontal at an angle ``yaw`` from the cell's +y axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack

from wsort.errors import UnreachableError
from wsort.robots.derived import BranchSeeds, RobotFacts, arm_azimuth, derive_facts, find_branches, turn_seed
from wsort.robots.model import build_models, camera_frame_name
from wsort.robots.spec import RobotSpec

if TYPE_CHECKING:
    from wsort.config.cell import Cell

IK_POSITION_TOL = 1e-7  # [m] convergence threshold on the position error
IK_ROTATION_TOL = 1e-6  # [rad] convergence threshold on the orientation error
IK_MAX_ITERATIONS = 60
IK_DAMPING = 1e-4  # Levenberg-Marquardt damping of the least-squares step
IK_NULL_GAIN = 0.5  # redundant arms: share of the way back to the seed taken in the null space per step
IK_MAX_STEP = 0.3  # [rad] redundant arms: largest joint change of one step
IK_NULL_UNTIL = 1e-3  # [m + rad] redundant arms: below this error the steps are plain least squares (they converge)
DUPLICATE_TOL = 1e-3  # [rad] two IK solutions closer than this (max-norm) are one branch
_DAMPING = IK_DAMPING * np.eye(6)
_X, _Y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
BRANCH_HEIGHTS = (0.08,)  # [m] tool height of the top-down pose at which the IK branches are found (one pose: a
# branch is one solution there; solutions of one branch at other heights would count twice)


def top_down_rotation(yaw: float, approach: np.ndarray = _X, reference: np.ndarray = _Y) -> np.ndarray:
    """Rotation of a tool frame pointing straight down, turned by ``yaw`` [rad] about the vertical.

    The tool's ``approach`` axis (a unit vector of the tool frame, default +x) points along -z of the cell;
    its ``reference`` axis (default +y) along ``(-sin yaw, cos yaw, 0)``. With the defaults, at yaw 0 the
    tool's +z points along the cell's +x.

    Returns:
        R_tool_to_cell, shape (3, 3).
    """
    c, s = math.cos(yaw), math.sin(yaw)
    # columns: the approach axis down, the reference axis at the yaw, their cross product (c, s, 0)
    world = np.array([[0.0, -s, c], [0.0, c, s], [-1.0, 0.0, 0.0]])
    if approach is _X and reference is _Y:
        return world
    return world @ tool_basis(approach, reference)


def tool_basis(approach: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """The rows (approach, reference, approach x reference) of a tool frame's axes, shape (3, 3)."""
    a, r = np.asarray(approach, dtype=float), np.asarray(reference, dtype=float)
    return np.array([a, r, np.cross(a, r)])


def pose_matrix(rotation: np.ndarray, position: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rotation
    T[:3, 3] = position
    return T


def top_down_pose(x: float, y: float, z: float, yaw: float, approach: np.ndarray = _X,
                  reference: np.ndarray = _Y) -> np.ndarray:
    """T_tool_to_cell for a top-down tool at (x, y, z) [m] with ``yaw`` [rad] (axes as :func:`top_down_rotation`)."""
    return pose_matrix(top_down_rotation(yaw, approach, reference), np.array([x, y, z]))


@dataclass(frozen=True)
class IKSolution:
    """One inverse-kinematics solution.

    Attributes:
        q: Arm configuration [rad], shape (n,).
        position_error: Tool position error [m].
        rotation_error: Tool orientation error [rad].
        iterations: Iterations used.
    """

    q: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int


class ArmKinematics:
    """Pinocchio model of one robot's arm (fingers locked)."""

    def __init__(self, robot: RobotSpec) -> None:
        self.robot = robot
        self.model: pin.Model = build_models(robot, robot.tool.lock_positions())[0]
        self.data: pin.Data = self.model.createData()
        self.nq = self.model.nq
        self.lower = self.model.lowerPositionLimit.copy()  # [rad]
        self.upper = self.model.upperPositionLimit.copy()  # [rad]
        self.tool_frame = self.model.getFrameId(robot.tool_frame)
        self.camera_frame = self.model.getFrameId(camera_frame_name(robot))
        self.approach = robot.approach  # the tool's approach axis in the tool frame, shape (3,)
        self.reference = robot.reference  # its reference (yaw) axis, shape (3,)
        self._basis = tool_basis(self.approach, self.reference)
        self._facts: RobotFacts | None = None
        self._branches: BranchSeeds | None = None

    # ---------------------------------------------------------------- top-down tool poses
    def top_down(self, x: float, y: float, z: float, yaw: float) -> np.ndarray:
        """T_tool_to_cell of this robot's tool pointing straight down at (x, y, z) [m], turned by ``yaw`` [rad]."""
        c, s = math.cos(yaw), math.sin(yaw)
        T = np.eye(4)
        T[:3, :3] = np.array([[0.0, -s, c], [0.0, c, s], [-1.0, 0.0, 0.0]]) @ self._basis
        T[:3, 3] = (x, y, z)
        return T

    def yaw_of(self, T_tool_to_cell: np.ndarray) -> float:
        """The yaw [rad] of a top-down tool pose: the angle of its reference axis from the cell's +y."""
        r = T_tool_to_cell[:3, :3] @ self.reference
        return math.atan2(-r[0], r[1])

    def yaws_of(self, Ts: np.ndarray) -> np.ndarray:
        """:meth:`yaw_of` of poses of shape (K, 4, 4) -> (K,)."""
        r = Ts[:, :3, :3] @ self.reference
        return np.arctan2(-r[:, 0], r[:, 1])

    def down_components(self, Ts: np.ndarray) -> np.ndarray:
        """The vertical component of the approach axis of poses (K, 4, 4) -> (K,) (-1: straight down)."""
        return Ts[:, 2, :3] @ self.approach

    def points_down(self, T_tool_to_cell: np.ndarray, tol: float = 0.01) -> bool:
        """The tool's approach axis points (within ``tol`` of its vertical component) straight down."""
        return bool((T_tool_to_cell[:3, :3] @ self.approach)[2] < -1.0 + tol)

    # ---------------------------------------------------------------- forward kinematics
    def frame_pose(self, q: np.ndarray, frame: str | int) -> np.ndarray:
        """T_frame_to_base [m], shape (4, 4), at configuration ``q``."""
        fid = frame if isinstance(frame, int) else self.model.getFrameId(frame)
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return pin.updateFramePlacement(self.model, self.data, fid).homogeneous  # (only this frame: the same
        # product as framesForwardKinematics makes for it)

    def T_tool_to_base(self, q: np.ndarray) -> np.ndarray:
        return self.frame_pose(q, self.tool_frame)

    def tool_positions(self, qs: np.ndarray) -> np.ndarray:
        """Tool frame origins [m] in the base frame at configurations ``qs``, shape (K, n) -> (K, 3).

        The same numbers as ``T_tool_to_base(q)[:3, 3]``, without computing every frame's placement.
        """
        model, data, fid = self.model, self.data, self.tool_frame
        out = np.empty((len(qs), 3))
        for k, q in enumerate(np.asarray(qs, dtype=float)):
            pin.forwardKinematics(model, data, q)
            out[k] = pin.updateFramePlacement(model, data, fid).translation
        return out

    def tool_poses(self, qs: np.ndarray) -> np.ndarray:
        """T_tool_to_base at configurations ``qs``, shape (K, n) -> (K, 4, 4): the same numbers as
        ``T_tool_to_base(q)`` for each, in one call."""
        model, data, fid = self.model, self.data, self.tool_frame
        out = np.empty((len(qs), 4, 4))
        for k, q in enumerate(np.asarray(qs, dtype=float)):
            pin.forwardKinematics(model, data, q)
            out[k] = pin.updateFramePlacement(model, data, fid).homogeneous
        return out

    def T_camera_to_base(self, q: np.ndarray) -> np.ndarray:
        """Pose of the camera's optical frame (z forward, x right, y down) in the base frame."""
        return self.frame_pose(q, self.camera_frame)

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> bool:
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    # ---------------------------------------------------------------- inverse kinematics
    def solve(self, T_target_to_base: np.ndarray, q_seed: np.ndarray, max_iterations: int = IK_MAX_ITERATIONS
              ) -> IKSolution | None:
        """Damped least-squares IK from one seed, clamped to the joint limits, in at most ``max_iterations``.

        A redundant arm (more than 6 joints) uses its null space to stay near the seed: each step adds
        ``(I - J+ J) g (q_seed - q)`` (``g`` = :data:`IK_NULL_GAIN`), which moves the joints toward the seed
        without moving the tool, and steps are capped at :data:`IK_MAX_STEP` (a least-squares step of a
        redundant arm can otherwise jump to a far corner of its self-motion manifold); near the target
        (:data:`IK_NULL_UNTIL`) plain least-squares steps finish the solve.

        Returns:
            The converged solution, or ``None`` when it does not converge inside the limits.
        """
        target = pin.SE3(T_target_to_base[:3, :3], T_target_to_base[:3, 3])
        model, data, fid = self.model, self.data, self.tool_frame
        lower, upper = self.lower, self.upper
        q = np.minimum(np.maximum(np.asarray(q_seed, dtype=float), lower), upper)  # np.clip, with less overhead
        target_p = target.translation
        redundant = self.nq > 6
        seed = q.copy()
        for it in range(max_iterations):
            pin.forwardKinematics(model, data, q)
            M = pin.updateFramePlacement(model, data, fid)  # (only the tool frame is needed)
            err_T = M.actInv(target)  # target expressed in the current tool frame
            err = pin.log6(err_T).vector
            dp, dr = target_p - M.translation, err[3:]
            pos_err = math.sqrt(dp.dot(dp))  # what np.linalg.norm computes, with less overhead
            rot_err = math.sqrt(dr.dot(dr))
            if pos_err < IK_POSITION_TOL and rot_err < IK_ROTATION_TOL:
                return IKSolution(q, pos_err, rot_err, it)
            J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL)
            Je = pin.Jlog6(err_T) @ J
            if redundant and pos_err + rot_err > IK_NULL_UNTIL:
                J_pinv = Je.T @ np.linalg.inv(Je @ Je.T + _DAMPING)
                dq = J_pinv @ err + (np.eye(self.nq) - J_pinv @ Je) @ (IK_NULL_GAIN * (seed - q))
                big = float(np.max(np.abs(dq)))
                if big > IK_MAX_STEP:
                    dq *= IK_MAX_STEP / big
            else:
                # (LAPACK's dgesv, as np.linalg.solve calls it, without its wrapper: a quarter of a step's time)
                _lu, _piv, x, info = lapack.dgesv(Je @ Je.T + _DAMPING, err)
                if info != 0:
                    return None
                dq = Je.T @ x
            q = np.minimum(np.maximum(q + dq, lower), upper)
        return None

    # ---------------------------------------------------------------- derived facts
    @property
    def facts(self) -> RobotFacts:
        """The yaw, azimuth and wrist joints (:mod:`wsort.robots.derived`)."""
        if self._facts is None:
            self._facts = derive_facts(self.model, self.tool_frame, self.approach, np.asarray(self.robot.home, float),
                                       str(self.robot.folder / "robot.yaml"))
        return self._facts

    def branches(self) -> BranchSeeds:
        """The IK branch seeds (:func:`wsort.robots.derived.find_branches`), found once per robot at top-down
        poses over its capture position (or, without one, 0.35 m in front of its base) and used everywhere
        after, each seed turned toward its target by the azimuth joint."""
        if self._branches is None:
            cap = self.robot.file.capture
            if cap is not None:
                x, y = cap.position[0], cap.position[1]
            else:
                T = self.robot.T_base_to_cell()
                x, y = (T[:3, :3] @ np.array([0.35, 0.0, 0.0]) + T[:3, 3])[:2]
            targets = [self.top_down(float(x), float(y), z, 0.0) for z in BRANCH_HEIGHTS]
            self._branches = find_branches(self.model, self.facts, self.tool_frame, np.asarray(self.robot.home, float),
                                           self.solve, targets, [np.asarray(s, float) for s in self.robot.ik_seeds])
        return self._branches

    def azimuth_of(self, q: np.ndarray) -> float:
        """The arm azimuth [rad] of the tool position at ``q`` about the azimuth joint's axis."""
        return arm_azimuth(self.T_tool_to_base(q)[:2, 3], self.facts.azimuth_axis_xy)

    def turned_toward(self, q: np.ndarray, x: float, y: float, azimuth: float | None = None) -> np.ndarray:
        """``q`` turned about the azimuth joint so that the tool points toward (x, y) [m]."""
        az = self.azimuth_of(q) if azimuth is None else azimuth
        return turn_seed(self.facts, q, az, (x, y))

    def seed_for(self, T_target_to_base: np.ndarray, seed: np.ndarray, azimuth: float | None = None) -> np.ndarray:
        """``seed`` turned toward the target by the azimuth joint, and its yaw joint turned so that the tool's
        yaw is the target's (when the target points down): the IK then only has to close a small gap."""
        x, y = float(T_target_to_base[0, 3]), float(T_target_to_base[1, 3])
        q = self.turned_toward(np.asarray(seed, dtype=float), x, y, azimuth)
        if self.points_down(T_target_to_base):
            f = self.facts
            d = _wrap(self.yaw_of(T_target_to_base) - self.yaw_of(self.T_tool_to_base(q)))
            v = q[f.yaw_joint] + f.yaw_sign * d
            lo, hi = self.lower[f.yaw_joint], self.upper[f.yaw_joint]
            for alt in (v, v - 2 * math.pi, v + 2 * math.pi):
                if lo <= alt <= hi:
                    q[f.yaw_joint] = alt
                    break
        return q

    def solve_all(self, T_target_to_base: np.ndarray, seeds: list[np.ndarray] | None = None) -> list[IKSolution]:
        """Every distinct IK branch found from ``seeds`` and the branch seeds, each turned toward the target
        (:meth:`seed_for`), within the joint limits."""
        all_seeds: list[np.ndarray] = []
        for s in seeds or []:
            all_seeds += [np.asarray(s, dtype=float), self.seed_for(T_target_to_base, s)]
        br = self.branches()
        all_seeds += [self.seed_for(T_target_to_base, q, float(az)) for q, az in zip(br.q, br.azimuths, strict=True)]
        found: list[IKSolution] = []
        for seed in all_seeds:
            sol = self.solve(T_target_to_base, seed)
            if sol is None:
                continue
            if all(np.max(np.abs(sol.q - f.q)) > DUPLICATE_TOL for f in found):
                found.append(sol)
        return found

    def ik(self, T_target_to_base: np.ndarray, q_near: np.ndarray | None = None, target: str = "tool pose") -> np.ndarray:
        """The IK solution closest (max joint displacement) to ``q_near``.

        Raises:
            UnreachableError: No solution inside the joint limits.
        """
        seeds = [np.asarray(q_near, dtype=float)] if q_near is not None else None
        sols = self.solve_all(T_target_to_base, seeds)
        if not sols:
            p = T_target_to_base[:3, 3]
            raise UnreachableError(f"{target} at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m",
                                   "no inverse-kinematics solution inside the joint limits")
        if q_near is None:
            return sols[0].q
        return min(sols, key=lambda s: float(np.max(np.abs(s.q - q_near)))).q


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


CAPTURE_MARGIN = 0.04  # [m] the derived capture view shows this much table around the recognition area


def capture_pose(cell: Cell, kin: ArmKinematics) -> np.ndarray:
    """T_tool_to_cell of the capture pose: robot.yaml's ``capture`` (the tool pointing down at a position, turned
    by a yaw), or, when it has none, the tool pose that puts the wrist camera straight above the recognition
    area's centre, image right along the cell's -y, at the height where the area and ``CAPTURE_MARGIN`` fit the
    image (the camera's mount relative to the tool is read from the model at home)."""
    cap = cell.robot.file.capture
    if cap is not None:
        x, y, z = cap.position
        return kin.top_down(x, y, z, math.radians(cap.yaw_deg))
    home = np.asarray(cell.robot.home, dtype=float)
    T_cam_in_tool = np.linalg.inv(kin.T_tool_to_base(home)) @ kin.T_camera_to_base(home)
    cam = cell.camera
    tan_h = math.tan(math.radians(cam.hfov_deg) / 2)
    tan_v = tan_h * cam.height / cam.width
    (sx, sy), (cx, cy) = cell.recognition_area.size, cell.recognition_area.center
    height = max((sy / 2 + CAPTURE_MARGIN) / tan_h, (sx / 2 + CAPTURE_MARGIN) / tan_v)
    T_cam = np.eye(4)
    T_cam[:3, :3] = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # x -> -y, y -> -x, z -> -z
    T_cam[:3, 3] = (cx, cy, height)
    return T_cam @ np.linalg.inv(T_cam_in_tool)


def capture_configuration(cell: Cell, kin: ArmKinematics, q_near: np.ndarray | None = None) -> np.ndarray:
    """The arm configuration of the capture pose (:func:`capture_pose`), the IK solution closest to ``q_near``
    (default: home).

    Raises:
        UnreachableError: The robot cannot reach its capture pose.
    """
    seed = np.asarray(q_near if q_near is not None else cell.robot.home, dtype=float)
    return kin.ik(capture_pose(cell, kin), seed, target="capture pose")


@cache
def arm_kinematics(robot: RobotSpec) -> ArmKinematics:
    """A cached model per robot (building it parses the URDF)."""
    return ArmKinematics(robot)
