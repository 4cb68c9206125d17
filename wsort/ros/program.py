"""What a cell was told to do, in order: timed trajectories and tool actions (a robot program).

A :class:`RobotProgram` is the neutral form between wsort and ROS 2: the commands a cell carried out, each with
the time it started [s] from the program's origin (the run's start, the arm at rest at its first pose). It is
built from a recorded run (:mod:`wsort.ros.recorder`), from an executed joint log (:func:`program_from_joint_log`)
or from ROS 2 messages (:mod:`wsort.ros.messages`), and written as messages, YAML or a bag.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from wsort.cell.joint_log import JointLog
from wsort.motion.trajectory import Trajectory, sample_times

ToolAction = Literal["grip", "release"]
TIME_TOL = 1e-6  # [s] two times closer than this are one time (ROS durations are whole nanoseconds)
STILL_STEP = 1e-7  # [rad] a logged step that moves no joint by more than this is the arm at rest (solver noise)


@dataclass(frozen=True)
class TrajectoryCommand:
    """Track ``trajectory`` from ``t_s`` [s] (program time) on.

    Attributes:
        t_s: Start time [s] from the program's origin.
        trajectory: Arm joints in the robot's order (robot.yaml ``arm_joints``).
    """

    t_s: float
    trajectory: Trajectory


@dataclass(frozen=True)
class ToolCommand:
    """Close the gripper / switch the vacuum on (``grip``) or the reverse (``release``) at ``t_s`` [s]."""

    t_s: float
    action: ToolAction


Command = TrajectoryCommand | ToolCommand


@dataclass(frozen=True)
class RobotProgram:
    """The commands of one run, in order.

    Attributes:
        commands: Trajectories and tool actions, by start time.
        metadata: What produced it (scenario, seed, robot, the run's outcome...), as plain YAML values.
    """

    commands: tuple[Command, ...]
    metadata: Mapping[str, Any] = field(default_factory=dict)

    @property
    def trajectories(self) -> list[TrajectoryCommand]:
        return [c for c in self.commands if isinstance(c, TrajectoryCommand)]

    @property
    def tool_commands(self) -> list[ToolCommand]:
        return [c for c in self.commands if isinstance(c, ToolCommand)]

    @property
    def duration_s(self) -> float:
        """Program time at the end of its last command's motion [s] (tool actuation not counted)."""
        ends = [c.t_s + (c.trajectory.duration if isinstance(c, TrajectoryCommand) else 0.0) for c in self.commands]
        return max(ends, default=0.0)


def program_from_joint_log(log: JointLog, q_start: np.ndarray, dt: float, actuation_s: float,
                           metadata: Mapping[str, Any] | None = None) -> RobotProgram:
    """The program that an executed joint log (joints.csv) shows.

    The log has one row per control step: the time after the step [s], the measured arm q [rad] and the tool's
    command (a gripper's opening [m], a cup's vacuum 1/0). A change of the tool column between two rows is a tool
    action at the start of the later row's step, followed by the tool's actuation time with the arm still. Between
    the end of one actuation and the next action, the rows from the last one at rest before the arm moves to the
    first one at rest after it form one trajectory. Velocities and accelerations are the central first and second
    differences of the measured positions at the log's rate.

    Args:
        log: The joint log.
        q_start: The arm at rest before the log's first row [rad], shape (n,) (the run's start pose).
        dt: The log's step [s].
        actuation_s: The tool's actuation time [s].
        metadata: Stored with the program.
    """
    t, q, tool = log.t, log.q, log.gripper
    if len(t) == 0:
        return RobotProgram((), dict(metadata or {}))
    t0 = float(t[0]) - dt
    # times[i]: the state after i steps, on the log's exact grid (joints.csv prints times to the microsecond, and
    # second differences over times rounded so would be off by up to 2 x 1e-6 / dt of the velocity)
    times = t0 + dt * np.arange(len(t) + 1)
    qs = np.vstack([np.asarray(q_start, dtype=float)[None, :], q])
    tools = np.concatenate([[tool[0]], tool])
    actions = [i - 1 for i in range(1, len(tools)) if tools[i] != tools[i - 1]]  # state index at each action
    vacuum = log.tool == "vacuum"
    act_steps = round(actuation_s / dt)
    starts = [0, *[a + act_steps for a in actions]]
    ends = [*actions, len(times) - 1]
    commands: list[Command] = []
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        if k > 0:
            i = actions[k - 1]
            up = tools[i + 1] > tools[i]
            commands.append(ToolCommand(float(times[i] - t0), "grip" if up == vacuum else "release"))
        part = _moving_part(times[a:b + 1], qs[a:b + 1])
        if part is not None:
            start, tr = part
            commands.append(TrajectoryCommand(float(start - t0), tr))
    return RobotProgram(tuple(commands), dict(metadata or {}))


def _moving_part(t: np.ndarray, q: np.ndarray) -> tuple[float, Trajectory] | None:
    """The rows from the last one at rest before the motion to the first one at rest after it, as a trajectory."""
    if len(t) < 2:
        return None
    moved = np.any(np.abs(np.diff(q, axis=0)) > STILL_STEP, axis=1)
    if not moved.any():
        return None
    first = int(np.argmax(moved))
    last = len(moved) - int(np.argmax(moved[::-1]))  # the row after the last step that moved
    tt, qq = t[first:last + 1] - t[first], q[first:last + 1]
    qd, qdd = differences(tt, qq)
    return float(t[first]), Trajectory(tt, qq, qd, qdd)


def differences(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Central differences on a (near-)uniform grid, zero velocity and acceleration-from-rest at the two ends."""
    qd = np.zeros_like(q)
    qdd = np.zeros_like(q)
    if len(t) >= 3:
        h = np.diff(t)
        qd[1:-1] = (q[2:] - q[:-2]) / (h[1:] + h[:-1])[:, None]
        qdd[1:-1] = 2 * ((q[2:] - q[1:-1]) / h[1:, None] - (q[1:-1] - q[:-2]) / h[:-1, None]) / (h[1:] + h[:-1])[:, None]
    return qd, qdd


def resample(traj: Trajectory, rate_hz: float) -> Trajectory:
    """``traj`` sampled every ``1 / rate_hz`` s plus its exact end: positions by the cubic Hermite interpolation of
    (q, qd) that the executor tracks between samples, velocities and accelerations linearly between the samples'
    (the identity when ``traj`` already has that grid)."""
    t_new = sample_times(traj.duration, rate_hz)
    if len(t_new) == len(traj.t) and np.allclose(t_new, traj.t, atol=TIME_TOL * 1e-3, rtol=0):
        return traj
    i = np.clip(np.searchsorted(traj.t, t_new, side="right") - 1, 0, len(traj.t) - 2)
    h = (traj.t[i + 1] - traj.t[i])[:, None]
    s = (t_new[:, None] - traj.t[i][:, None]) / h
    q0, q1, v0, v1 = traj.q[i], traj.q[i + 1], traj.qd[i], traj.qd[i + 1]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    q = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1
    # velocities and accelerations linear between the samples': exact where the acceleration is constant, and never
    # beyond the samples' own (the cubic's derivatives overshoot in the interval of a bang-bang switch)
    qd = (1 - s) * v0 + s * v1
    qdd = (1 - s) * traj.qdd[i] + s * traj.qdd[i + 1]
    return Trajectory(t_new, q, qd, qdd)


def sampling_rate(traj: Trajectory) -> float:
    """The rate [Hz] of a trajectory's sample grid (its median step; ``nan`` with fewer than two samples)."""
    if len(traj.t) < 2:
        return math.nan
    return float(1.0 / np.median(np.diff(traj.t)))


def joint_order(names: Sequence[str], robot_names: Sequence[str]) -> list[int]:
    """For each robot joint, the column of ``names`` holding it (``names`` a permutation of ``robot_names``)."""
    return [list(names).index(n) for n in robot_names]


__all__ = ["STILL_STEP", "TIME_TOL", "Command", "RobotProgram", "ToolAction", "ToolCommand", "TrajectoryCommand", "differences", "joint_order",
           "program_from_joint_log", "resample", "sampling_rate"]
