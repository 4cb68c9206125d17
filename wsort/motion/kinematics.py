"""Forward and inverse kinematics of the arm, with Pinocchio.

The model is built from the robot's URDF with the finger joints locked (they do not move the tool frame),
so configurations ``q`` are the arm joints only, shape ``(n,)``, in rad, in the order of
``RobotSpec.arm_joints``. Transforms are 4x4 homogeneous matrices named ``T_<frame>_to_<frame>``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from wsort.config import RobotSpec
from wsort.errors import UnreachableError

IK_POSITION_TOL = 1e-7  # [m] convergence threshold on the position error
IK_ROTATION_TOL = 1e-6  # [rad] convergence threshold on the orientation error
IK_MAX_ITERATIONS = 60
IK_DAMPING = 1e-4  # Levenberg-Marquardt damping of the least-squares step
DUPLICATE_TOL = 1e-3  # [rad] two IK solutions closer than this (max-norm) are one branch
_DAMPING = IK_DAMPING * np.eye(6)


def top_down_rotation(yaw: float) -> np.ndarray:
    """Rotation of a tool frame pointing straight down, turned by ``yaw`` [rad] about the vertical.

    The tool's approach axis (+x) points along -z of the base; its closing axis (+y) is
    ``(-sin yaw, cos yaw, 0)``; at yaw 0 the tool's +z points along the base's +x.

    Returns:
        R_tool_to_base, shape (3, 3).
    """
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[0.0, -s, c], [0.0, c, s], [-1.0, 0.0, 0.0]])


def pose_matrix(rotation: np.ndarray, position: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rotation
    T[:3, 3] = position
    return T


def top_down_pose(x: float, y: float, z: float, yaw: float) -> np.ndarray:
    """T_tool_to_base for a top-down tool at (x, y, z) [m] with ``yaw`` [rad]."""
    return pose_matrix(top_down_rotation(yaw), np.array([x, y, z]))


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
        full = pin.buildModelFromUrdf(str(robot.urdf))
        lock = [full.getJointId(name) for name in robot.finger_joints]
        q_ref = pin.neutral(full)
        for name, value in zip(robot.finger_joints, robot.finger_positions(0.02), strict=True):
            q_ref[full.joints[full.getJointId(name)].idx_q] = value
        self.model: pin.Model = pin.buildReducedModel(full, lock, q_ref)
        self.data: pin.Data = self.model.createData()
        names = [self.model.names[i] for i in range(1, self.model.njoints)]
        if names != list(robot.arm_joints):
            raise ValueError(f"URDF arm joints {names} differ from the robot data's arm_joints {robot.arm_joints}")
        self.nq = self.model.nq
        self.lower = self.model.lowerPositionLimit.copy()  # [rad]
        self.upper = self.model.upperPositionLimit.copy()  # [rad]
        self.tool_frame = self.model.getFrameId(robot.tool_frame)
        self.camera_frame = self.model.getFrameId(robot.camera_frame)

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
    def solve(self, T_target_to_base: np.ndarray, q_seed: np.ndarray) -> IKSolution | None:
        """Damped least-squares IK from one seed, clamped to the joint limits.

        Returns:
            The converged solution, or ``None`` when it does not converge inside the limits.
        """
        target = pin.SE3(T_target_to_base[:3, :3], T_target_to_base[:3, 3])
        model, data, fid = self.model, self.data, self.tool_frame
        lower, upper = self.lower, self.upper
        q = np.minimum(np.maximum(np.asarray(q_seed, dtype=float), lower), upper)  # np.clip, with less overhead
        target_p = target.translation
        for it in range(IK_MAX_ITERATIONS):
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
            dq = Je.T @ np.linalg.solve(Je @ Je.T + _DAMPING, err)
            q = np.minimum(np.maximum(q + dq, lower), upper)
        return None

    def solve_all(self, T_target_to_base: np.ndarray, seeds: list[np.ndarray] | None = None) -> list[IKSolution]:
        """Every distinct IK branch found from the robot's seeds (and ``seeds``), within the joint limits.

        The robot's seeds have their first (waist) joint turned toward the target, front and back.
        """
        x, y = T_target_to_base[0, 3], T_target_to_base[1, 3]
        azimuth = math.atan2(y, x)
        all_seeds: list[np.ndarray] = list(seeds or [])
        for s in self.robot.ik_seeds:
            for a in (azimuth, _wrap(azimuth + math.pi)):
                q = np.array(s, dtype=float)
                q[0] = a
                all_seeds.append(q)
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


@cache
def arm_kinematics(robot: RobotSpec) -> ArmKinematics:
    """A cached model per robot (building it parses the URDF)."""
    return ArmKinematics(robot)
