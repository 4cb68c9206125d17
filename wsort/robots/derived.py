"""Facts about a robot derived from its kinematics, never written per robot.

* **The yaw joint**: the joint that turns the tool about its approach axis. It must be the last arm joint,
  with its axis along the approach axis through the tool frame's origin (true of every wrist that ends in a
  flange: the wx250s, UR5, iiwa, Panda); then turning it only turns the tool about that axis, so IK solved for
  one tool yaw gives every other yaw by moving that joint alone.
* **The azimuth joint**: the first arm joint whose axis is vertical (the base's waist); turning it turns the
  whole arm about the vertical, so an IK seed is pointed at a target by that joint alone.
* **The wrist joints**: the joints whose acceleration responds most to a force at the tool (``M^-1 J^T``,
  Pinocchio's CRBA and Jacobian): the ones a held object's contact shakes in PyBullet, planned with
  acceleration headroom while carrying.
* **IK branch seeds**: distinct IK solutions of a top-down pose over the recognition area found from the
  robot's own seeds, its home and seeded random configurations, clustered (no per-robot branch algebra).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wsort.errors import ConfigError

AXIS_TOL = 1e-6  # a joint axis this close (norm of the cross product) to a direction is along it
AXIS_THROUGH_TOL = 1e-4  # [m] a joint axis this close to the tool origin passes through it
WRIST_SHARE = 0.25  # a joint whose acceleration responds at least this share of the most responsive one's is a wrist joint
WRIST_LEVER = 0.02  # [m] torques at the tool counted as forces at this lever (an object's half size)
BRANCH_RANDOM_SEEDS = 48  # random configurations tried when looking for IK branches
BRANCH_SEED = 1234  # their RNG seed (the branches are deterministic)
BRANCH_DISTINCT = 0.5  # [rad] solutions farther apart than this (max-norm, yaw joint left out) are distinct branches
# (a redundant arm has a continuum of solutions: its branch seeds are samples of it at least this far apart)
MAX_BRANCHES = 8  # at most this many branches are kept (the ones nearest home, by max-norm)
MAP_SAMPLES = ((0.0, 0.0, 0.0), (0.06, 0.05, -0.04), (-0.05, -0.07, 0.05), (0.03, -0.1, 0.0), (-0.04, 0.08, -0.05),
               (0.07, 0.02, 0.06))  # (dx, dy, dz) [m] around the reference pose, the tool turned with the arm
MAP_MIN_SAMPLES = 4  # samples where both branches solve, needed to accept a branch map
MAP_TOL = 1e-6  # [rad] a branch map must hold this exactly at every sample


@dataclass(frozen=True)
class RobotFacts:
    """What the planner needs to know of an arm beyond its model.

    Attributes:
        yaw_joint: Index of the joint that turns the tool about its approach axis (the last one).
        yaw_sign: Tool yaw change [rad] per radian of that joint at a top-down pose (+1 or -1).
        azimuth_joint: Index of the first joint with a vertical axis.
        azimuth_sign: Arm azimuth change per radian of that joint (+1 or -1).
        azimuth_axis_xy: Where that axis meets the table [m], cell frame.
        wrist_joints: Indices of the joints whose acceleration a force at the tool moves most.
    """

    yaw_joint: int
    yaw_sign: float
    azimuth_joint: int
    azimuth_sign: float
    azimuth_axis_xy: tuple[float, float]
    wrist_joints: tuple[int, ...]


@dataclass(frozen=True)
class BranchMap:
    """A kinematic identity between two IK branches, found numerically: the branch-``k`` solution of any
    top-down pose is ``sign * q0 + offset`` (per joint) of the branch-0 one, in every joint but the yaw joint
    (which the planner sets for the tool yaw it wants). E.g. a wrist flip: roll the forearm half a turn and bend
    the wrist the other way.

    Attributes:
        sign: Per joint, +1 or -1, shape (n,) (the yaw joint's: +1).
        offset: Per joint [rad], in (-pi, pi], shape (n,) (the yaw joint's: 0).
    """

    sign: np.ndarray
    offset: np.ndarray

    def apply(self, q0: np.ndarray) -> np.ndarray:
        return self.sign * q0 + self.offset

    def invert(self, qk: np.ndarray) -> np.ndarray:
        """The branch-0 configuration that this map takes to ``qk``."""
        return self.sign * (qk - self.offset)


@dataclass(frozen=True)
class BranchSeeds:
    """IK seeds, one per branch found, for top-down poses near where they were found.

    Attributes:
        q: The seeds [rad], shape (B, n).
        azimuths: The arm azimuth [rad] of each seed's tool position (see :func:`turn_seed`).
        maps: Per branch, its :class:`BranchMap` from branch 0 (``None``: no such identity; solve it).
    """

    q: np.ndarray
    azimuths: np.ndarray
    maps: tuple[BranchMap | None, ...] = ()


def _joint_axes(model: pin.Model, data: pin.Data, q: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per arm joint: its axis direction and origin in the world frame at ``q``."""
    pin.forwardKinematics(model, data, q)
    out = []
    for j in range(1, model.njoints):
        jm = model.joints[j]
        short = jm.shortname()
        local = {"JointModelRX": (1.0, 0, 0), "JointModelRY": (0, 1.0, 0), "JointModelRZ": (0, 0, 1.0)}.get(short)
        if local is None:
            local = tuple(jm.extract().axis) if "RevoluteUnaligned" in short else None
        if local is None:
            raise ValueError(f"joint {model.names[j]} is not revolute ({short}); wsort plans revolute arms")
        M = data.oMi[j]
        out.append((M.rotation @ np.asarray(local, dtype=float), M.translation.copy()))
    return out


def derive_facts(model: pin.Model, tool_frame: int, approach: np.ndarray, home: np.ndarray,
                 source: str = "robot.yaml") -> RobotFacts:
    """Derive :class:`RobotFacts` (see the module docstring).

    Args:
        model: The arm's reduced model (arm joints only, base placed in the cell frame).
        tool_frame: The tool frame's id.
        approach: The approach axis in the tool frame, shape (3,).
        home: The home configuration [rad].
        source: The robot file, for error messages.

    Raises:
        ConfigError: The last joint does not turn the tool about its approach axis, or no joint is vertical.
    """
    data = model.createData()
    n = model.nq
    axes = _joint_axes(model, data, home)
    M_tool = pin.updateFramePlacement(model, data, tool_frame)
    R_tool, p_tool = M_tool.rotation, M_tool.translation
    a_world = R_tool @ approach
    yaw_axis, yaw_origin = axes[-1]
    off = np.cross(yaw_axis, p_tool - yaw_origin)
    if np.linalg.norm(np.cross(yaw_axis, a_world)) > AXIS_TOL or np.linalg.norm(off) > AXIS_THROUGH_TOL:
        raise ConfigError(source, "approach_axis", f"the last arm joint ({model.names[n]}) must turn the tool about "
                          "its approach axis through the tool frame's origin")
    yaw_sign = -float(np.sign(np.dot(R_tool.T @ yaw_axis, approach)))
    vertical = [j for j, (ax, _o) in enumerate(axes) if abs(ax[2]) > 1 - AXIS_TOL]
    if not vertical:
        raise ConfigError(source, "arm_joints", "no arm joint turns the arm about the vertical (a base waist)")
    az = vertical[0]
    az_axis, az_origin = axes[az]
    wrist = _wrist_joints(model, data, tool_frame, home)
    return RobotFacts(yaw_joint=n - 1, yaw_sign=yaw_sign, azimuth_joint=az, azimuth_sign=float(np.sign(az_axis[2])),
                      azimuth_axis_xy=(float(az_origin[0]), float(az_origin[1])), wrist_joints=wrist)


def _wrist_joints(model: pin.Model, data: pin.Data, tool_frame: int, q: np.ndarray) -> tuple[int, ...]:
    """The joints whose acceleration responds most to a disturbance at the tool: per joint, the norm of its
    row of ``M(q)^-1 J(q)^T`` (joint accelerations per unit force at the tool, torques taken as forces at
    :data:`WRIST_LEVER`), kept when at least :data:`WRIST_SHARE` of the largest. A held object's contact
    pushes the tool every step; these are the joints where that shows in the measured accelerations."""
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T
    pin.computeJointJacobians(model, data, q)
    J = pin.getFrameJacobian(model, data, tool_frame, pin.LOCAL)
    W = np.diag([1.0, 1.0, 1.0, WRIST_LEVER, WRIST_LEVER, WRIST_LEVER])
    response = np.linalg.norm(np.linalg.solve(M, J.T) @ W, axis=1)
    return tuple(int(j) for j in np.flatnonzero(response >= WRIST_SHARE * response.max()))


def arm_azimuth(p_xy: np.ndarray, axis_xy: tuple[float, float]) -> float:
    """The azimuth [rad] of a point about the azimuth joint's axis."""
    return math.atan2(float(p_xy[1]) - axis_xy[1], float(p_xy[0]) - axis_xy[0])


def find_branches(model: pin.Model, facts: RobotFacts, tool_frame: int, home: np.ndarray, solve: object,
                  targets: list[np.ndarray], extra_seeds: list[np.ndarray]) -> BranchSeeds:
    """Distinct IK solutions of the ``targets`` (top-down tool poses), from ``extra_seeds`` (the robot's own),
    home and :data:`BRANCH_RANDOM_SEEDS` seeded random configurations: the branch seeds, nearest home first.

    ``solve(T_target, q_seed) -> IKSolution | None`` is the arm's IK from one seed.
    """
    data = model.createData()
    yaw, axis_xy = facts.yaw_joint, facts.azimuth_axis_xy
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    rng = np.random.default_rng(BRANCH_SEED)
    lo, hi = np.maximum(lower, -math.pi), np.minimum(upper, math.pi)
    randoms = [rng.uniform(lo, hi) for _ in range(BRANCH_RANDOM_SEEDS)]
    found: list[np.ndarray] = []
    keep = np.ones(model.nq, dtype=bool)
    keep[yaw] = False
    for T in targets:
        for seed in [*extra_seeds, home, *randoms]:
            sol = solve(T, seed)  # type: ignore[operator]
            if sol is None:
                continue
            q = sol.q
            if all(np.max(np.abs((q - f)[keep])) > BRANCH_DISTINCT for f in found):
                found.append(q)
    found.sort(key=lambda q: float(np.max(np.abs((q - home)[keep]))))
    found = found[:MAX_BRANCHES]
    seeds = np.array(found).reshape(-1, model.nq)
    azimuths = np.zeros(len(seeds))
    for i, q in enumerate(seeds):
        pin.forwardKinematics(model, data, q)
        azimuths[i] = arm_azimuth(pin.updateFramePlacement(model, data, tool_frame).translation, axis_xy)
    maps = _branch_maps(facts, seeds, azimuths, targets[0], solve)
    return BranchSeeds(seeds, azimuths, maps)


def _branch_maps(facts: RobotFacts, seeds: np.ndarray, azimuths: np.ndarray, T_ref: np.ndarray, solve: object
                 ) -> tuple[BranchMap | None, ...]:
    """Per branch, the per-joint ``sign * q0 + offset`` identity from branch 0, when one holds.

    Every branch is solved at :data:`MAP_SAMPLES` top-down poses around ``T_ref`` (moved and raised, the tool
    turned with the arm's azimuth) from its seed turned toward each; a joint other than the yaw joint fits when
    ``q_k - s q_0`` (wrapped into (-pi, pi]) is the same at every sample within :data:`MAP_TOL`, for s = +1 or
    -1. A branch with every joint fitting gets the map; the planner then derives its solutions from branch 0's
    instead of solving (and still checks each by forward kinematics).
    """
    if len(seeds) < 2:
        return (None,) * len(seeds)
    c, s = math.cos, math.sin
    az_ref = arm_azimuth(T_ref[:2, 3], facts.azimuth_axis_xy)
    samples = []
    for dx, dy, dz in MAP_SAMPLES:
        dyaw = arm_azimuth(T_ref[:2, 3] + (dx, dy), facts.azimuth_axis_xy) - az_ref
        T = T_ref.copy()
        R = np.array([[c(dyaw), -s(dyaw), 0.0], [s(dyaw), c(dyaw), 0.0], [0.0, 0.0, 1.0]])
        T[:3, :3] = R @ T[:3, :3]
        T[:3, 3] += (dx, dy, dz)
        samples.append(T)
    sols: list[list[np.ndarray | None]] = []
    for k in range(len(seeds)):
        row = []
        for T in samples:
            sol = solve(T, turn_seed(facts, seeds[k], float(azimuths[k]), (float(T[0, 3]), float(T[1, 3]))))  # type: ignore[operator]
            row.append(None if sol is None else sol.q)
        sols.append(row)
    maps: list[BranchMap | None] = [None]
    for k in range(1, len(seeds)):
        pairs = [(a, b) for a, b in zip(sols[0], sols[k], strict=True) if a is not None and b is not None]
        if len(pairs) < MAP_MIN_SAMPLES:
            maps.append(None)
            continue
        q0s, qks = np.array([a for a, _ in pairs]), np.array([b for _, b in pairs])
        sign, offset = np.ones(seeds.shape[1]), np.zeros(seeds.shape[1])
        ok = True
        for j in range(seeds.shape[1]):
            if j == facts.yaw_joint:
                continue
            for sg in (1.0, -1.0):
                d = _wrap_pi(qks[:, j] - sg * q0s[:, j])
                spread = _wrap_pi(d - d[0])
                if np.max(np.abs(spread)) <= MAP_TOL:
                    sign[j], offset[j] = sg, float(_wrap_pi(d[0] + np.mean(spread)))  # (the IK's noise averaged)
                    break
            else:
                ok = False
                break
        maps.append(BranchMap(sign, offset) if ok else None)
    return tuple(maps)


def _wrap_pi(a: np.ndarray) -> np.ndarray:
    """Angles wrapped into (-pi, pi]."""
    return math.pi - np.mod(math.pi - np.asarray(a, dtype=float), 2 * math.pi)


def turn_seed(facts: RobotFacts, seed: np.ndarray, seed_azimuth: float, target_xy: tuple[float, float]) -> np.ndarray:
    """``seed`` (whose tool lies at ``seed_azimuth`` [rad]) turned about the azimuth joint toward ``target_xy`` [m]."""
    q = np.array(seed, dtype=float)
    d = arm_azimuth(np.asarray(target_xy), facts.azimuth_axis_xy) - seed_azimuth
    q[facts.azimuth_joint] += facts.azimuth_sign * ((d + math.pi) % (2 * math.pi) - math.pi)
    return q


__all__ = ["BranchMap", "BranchSeeds", "RobotFacts", "arm_azimuth", "derive_facts", "find_branches", "turn_seed"]
