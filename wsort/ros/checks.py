"""What a robot's driver would refuse: joint names it does not have, and motion over its limits.

A trajectory is checked at its own sampling rate, as a driver sees it: every point's velocity and acceleration,
the mean acceleration between two points (|qd[k+1] - qd[k]| / dt, :func:`~wsort.motion.limits.check_limits`), and
the first and second divided differences of the positions, which are what a driver that interpolates the
positions alone commands. All within the planner's own tolerance (``LIMIT_REL_TOL`` relative, ``LIMIT_ABS_TOL``
absolute).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wsort.errors import TrajectoryRefused
from wsort.motion.constants import LIMIT_ABS_TOL, LIMIT_REL_TOL
from wsort.motion.limits import check_limits
from wsort.motion.trajectory import Trajectory
from wsort.ros.program import RobotProgram, TrajectoryCommand

STRETCH_MARGIN = 1e-4  # relative room left below the limit by a stretched trajectory (rounding of its times)


@dataclass(frozen=True)
class LimitUse:
    """The worst use of the limits over a program.

    Attributes:
        velocity_ratio: max |qd| / vmax over every trajectory, point and joint (divided differences included).
        acceleration_ratio: max |qdd| / amax likewise.
    """

    velocity_ratio: float
    acceleration_ratio: float


def trajectory_limit_use(traj: Trajectory, vmax: np.ndarray, amax: np.ndarray) -> tuple[float, float, int, int, float]:
    """Velocity and acceleration ratio of one trajectory, the worst joints and the time [s] of the worst ratio."""
    rep = check_limits(traj, vmax, amax)
    v, a, jv, ja = rep.velocity_ratio, rep.acceleration_ratio, rep.worst_joint_velocity, rep.worst_joint_acceleration
    t_worst = float(traj.t[int(np.argmax(np.abs(traj.qdd[:, ja])))]) if len(traj.t) else 0.0
    if len(traj.t) >= 3:
        h = np.diff(traj.t)
        d1 = np.diff(traj.q, axis=0) / h[:, None]
        d2 = 2 * np.diff(d1, axis=0) / (h[1:] + h[:-1])[:, None]
        rv = np.maximum(np.abs(d1) - LIMIT_ABS_TOL, 0.0) / vmax
        ra = np.maximum(np.abs(d2) - LIMIT_ABS_TOL, 0.0) / amax
        if rv.max() > v:
            v, jv = float(rv.max()), int(np.argmax(rv.max(axis=0)))
        if ra.max() > a:
            k = int(np.argmax(ra.max(axis=1)))
            a, ja, t_worst = float(ra.max()), int(np.argmax(ra[k])), float(traj.t[k + 1])
    return v, a, jv, ja, t_worst


def check_program_limits(program: RobotProgram, vmax: Sequence[float], amax: Sequence[float], joint_names: Sequence[str],
                         source: object) -> LimitUse:
    """Refuse a program whose trajectories exceed the limits at their sampling rate.

    Args:
        program: Its trajectories' columns in the robot's joint order.
        vmax: [rad/s] per joint; amax: [rad/s^2] per joint.
        joint_names: Names for the message (the driver's).
        source: The file or run, for the message.

    Raises:
        TrajectoryRefused: The first trajectory over a limit: which, the joint, the value, the limit and when.
    """
    v_lim, a_lim = np.asarray(vmax, dtype=float), np.asarray(amax, dtype=float)
    worst_v = worst_a = 0.0
    for i, cmd in enumerate(program.trajectories):
        v, a, jv, ja, t_worst = trajectory_limit_use(cmd.trajectory, v_lim, a_lim)
        if v > 1.0 + LIMIT_REL_TOL:
            raise TrajectoryRefused(source, f"trajectory {i + 1} exceeds the velocity limit of {joint_names[jv]}: "
                                    f"{v * v_lim[jv]:.4f} rad/s > {v_lim[jv]:g} rad/s ({v:.4f} x the limit)")
        if a > 1.0 + LIMIT_REL_TOL:
            raise TrajectoryRefused(source, f"trajectory {i + 1} exceeds the acceleration limit of {joint_names[ja]}: "
                                    f"{a * a_lim[ja]:.4f} rad/s^2 > {a_lim[ja]:g} rad/s^2 ({a:.4f} x the limit) "
                                    f"at t = {t_worst:.4f} s")
        worst_v, worst_a = max(worst_v, v), max(worst_a, a)
    return LimitUse(worst_v, worst_a)


def stretch_to_limits(program: RobotProgram, vmax: Sequence[float], amax: Sequence[float],
                      ) -> tuple[RobotProgram, tuple[float, ...]]:
    """Slow down, in time alone, each trajectory that exceeds the limits: by the least factor that brings it within.

    A trajectory ``q(t)`` played as ``q(t / s)`` has velocities ``qd / s`` and accelerations ``qdd / s^2`` at every
    point and in every divided difference, so ``s = max(1, r_v, sqrt(r_a))`` (the ratios of
    :func:`trajectory_limit_use`) puts it within them; the path is unchanged. For an executed joint log, whose
    measured positions carry the physics' noise (a few percent of the acceleration limit at single samples while
    a cube is held), this is what keeps an export within the limits.

    Returns:
        The program (later commands keep their times: one due before a stretched trajectory ends starts when it
        ends), and each trajectory's factor (1.0: unchanged).
    """
    from dataclasses import replace

    v_lim, a_lim = np.asarray(vmax, dtype=float), np.asarray(amax, dtype=float)
    factors = []
    commands = []
    for c in program.commands:
        if isinstance(c, TrajectoryCommand):
            v, a, *_ = trajectory_limit_use(c.trajectory, v_lim, a_lim)
            s = max(1.0, v, float(np.sqrt(a)))
            if s > 1.0:
                s *= 1.0 + STRETCH_MARGIN
                tr = c.trajectory
                c = replace(c, trajectory=Trajectory(tr.t * s, tr.q, tr.qd / s, tr.qdd / s**2))
            factors.append(s)
        commands.append(c)
    return RobotProgram(tuple(commands), program.metadata), tuple(factors)


def check_joint_names(names: Sequence[str], robot_names: Sequence[str], source: object, robot: str) -> None:
    """Refuse joint names that are not exactly the robot's (in any order).

    Raises:
        TrajectoryRefused: Names the unknown or missing joints and lists the robot's.
    """
    unknown = [n for n in names if n not in robot_names]
    missing = [n for n in robot_names if n not in names]
    dup = sorted({n for n in names if list(names).count(n) > 1})
    if unknown or missing or dup:
        what = "; ".join(p for p in (f"joint(s) {', '.join(unknown)} not on the robot" if unknown else "",
                                     f"missing {', '.join(missing)}" if missing else "",
                                     f"repeated {', '.join(dup)}" if dup else "") if p)
        raise TrajectoryRefused(source, f"joint_names: {what}; {robot} has {', '.join(robot_names)}")


def first_trajectory(program: RobotProgram) -> TrajectoryCommand | None:
    ts = program.trajectories
    return ts[0] if ts else None


__all__ = ["STRETCH_MARGIN", "LimitUse", "check_joint_names", "check_program_limits", "first_trajectory", "stretch_to_limits",
           "trajectory_limit_use"]
