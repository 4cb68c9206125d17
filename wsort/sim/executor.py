"""Executing timed trajectories and the tool in the physics world.

:class:`Robot` tracks a :class:`~wsort.motion.trajectory.Trajectory` with PyBullet's joint position control,
one set point per physics step (240 Hz), and works the robot's tool (:mod:`wsort.sim.tools`): a gripper closes
under its force limit and carries a cube by finger friction alone, a suction cup pulls a sealed object with a
bounded force; nothing is ever welded to the arm or teleported. Every step is logged in a
:class:`JointLog` and reported to an optional callback.

Set points. Step ``k`` (from ``t_k`` to ``t_k + dt``) commands the position ``q(t_k)`` and the secant
velocity ``(q(t_k + dt) - q(t_k)) / dt`` as feed-forward. With the world's gains (kp = kd = 1, see
:mod:`wsort.sim.world`) the joint motor then ends the step on ``q(t_k + dt)``: the measured joint
positions are the trajectory's 240 Hz samples up to solver noise (~1e-5 rad). Feeding the trajectory's
own velocity ``qd(t_k)`` instead lands on ``q(t_k) + dt * qd(t_k)``, which turns every jump of the
acceleration (bang-bang switches) into a one-sample spike of the measured acceleration of up to twice
the limit; the secant velocity avoids that.

Between the trajectory's samples the set point is a cubic Hermite interpolation of (q, qd) (exact for
the piecewise-constant-acceleration segments of a time-optimal profile), so a coarsely sampled trajectory
does not turn into a polygon with velocity jumps at its knots.

Grasp checks. :meth:`Robot.holds` uses the tool's own sensor only (the measured finger gap, the vacuum
switch), as a real arm could. The ground-truth helpers :func:`contacts`, :func:`cube_in_tool`, :func:`cube_on_pad` and
:func:`inside_margin` read the simulator and are for tests and scoring only.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from wsort.cell.joint_log import JointLog, tool_column
from wsort.cell.results import ExecutionResult, StepCallback, StepEvent, ToolReading
from wsort.errors import ExecutionError
from wsort.motion.trajectory import Trajectory
from wsort.sim.world import SimWorld

log = logging.getLogger(__name__)

START_TOLERANCE = 1e-3  # [rad] a trajectory must start this close (max-norm) to the measured arm position
TIME_EPS = 1e-9  # [s] slack when comparing sample times


class Robot:
    """The arm and gripper of a :class:`SimWorld`, driven at the simulation rate.

    Args:
        world: The world to act in.
        on_step: Called after every physics step this robot takes (video frames, progress display).
        log: Log to append to (default: a new one, :attr:`log`).
    """

    def __init__(self, world: SimWorld, on_step: StepCallback | None = None, log: JointLog | None = None) -> None:
        self.world = world
        self.on_step = on_step
        self.log = log if log is not None else JointLog(world.cell.robot.arm_joints, tool_column(world.cell))
        self.steps = 0
        self._q_hold = world.arm_q()  # [rad] the set point held between moves

    # ------------------------------------------------------------------ arm
    def execute(self, traj: Trajectory) -> ExecutionResult:
        """Track ``traj`` one set point per physics step, then hold its final pose.

        Raises:
            ExecutionError: The trajectory does not start at the measured arm position.
            ValueError: The trajectory has the wrong number of joints.
        """
        w = self.world
        names = w.cell.robot.arm_joints
        if traj.q.shape[1] != len(names):
            raise ValueError(f"trajectory has {traj.q.shape[1]} joints, the arm {len(names)}")
        q_now = w.arm_q()
        dev = np.abs(traj.start - q_now)
        if dev.max() > START_TOLERANCE:
            j = int(dev.argmax())
            raise ExecutionError(names[j], float(traj.start[j]), float(q_now[j]), START_TOLERANCE)
        dt, t0 = w.dt, w.time
        n_steps = max(1, math.ceil(traj.duration / dt - TIME_EPS))
        err = np.zeros(len(names))
        vmax = np.zeros(len(names))
        q_prev = q_now
        q_next = _sample(traj, 0.0)
        for k in range(n_steps):
            q_k, q_next = q_next, _sample(traj, (k + 1) * dt)
            w.command_arm(q_k, (q_next - q_k) / dt)
            q = self._step("move")
            err = np.maximum(err, np.abs(q - q_next))
            vmax = np.maximum(vmax, np.abs(q - q_prev) / dt)
            q_prev = q
        self._q_hold = traj.end.copy()
        w.command_arm(self._q_hold, np.zeros(len(names)))
        final = float(np.abs(w.arm_q() - traj.end).max())
        return ExecutionResult(duration_s=n_steps * dt, steps=n_steps, start_time_s=t0,
                               max_tracking_error_rad=float(err.max()),
                               max_tracking_error_per_joint_rad=tuple(float(e) for e in err),
                               final_error_rad=final, max_velocity_rad_s=tuple(float(v) for v in vmax))

    def hold(self, duration_s: float, phase: str = "hold") -> None:
        """Hold the arm still for ``duration_s`` [s] of simulated time.

        The set point is the last trajectory's end, or the measured position when the arm is no longer there
        (e.g. after :meth:`SimWorld.set_arm`).
        """
        w = self.world
        q_now = w.arm_q()
        if np.abs(q_now - self._q_hold).max() > START_TOLERANCE:
            self._q_hold = q_now
        w.command_arm(self._q_hold, np.zeros(len(self._q_hold)))
        for _ in range(max(0, round(duration_s / w.dt))):
            self._step(phase)

    # ------------------------------------------------------------------ tool
    def grip(self) -> ToolReading:
        """Close the fingers on an object (commanded fully closed, so they squeeze it with the force limit) or
        switch the vacuum on, for the tool's actuation time with the arm still; the tool's reading after."""
        self.world.tool.grip()
        self.hold(self.world.cell.tool.actuation_time, "grip")
        return self.tool_reading()

    def release(self) -> ToolReading:
        """Open the fingers or switch the vacuum off, for the actuation time with the arm still."""
        self.world.tool.release()
        self.hold(self.world.cell.tool.actuation_time, "release")
        return self.tool_reading()

    def tool_reading(self) -> ToolReading:
        """The tool's own sensor: finger gap (a gap at the object's width holds it), or the vacuum seal."""
        return self.world.tool.reading(self.world.cell.cube.edge)

    def holds(self) -> bool:
        """Whether the tool holds an object, from its own sensor alone."""
        return self.tool_reading().holds

    # ------------------------------------------------------------------ stepping
    def _step(self, phase: str) -> np.ndarray:
        w = self.world
        w.step()
        self.steps += 1
        q = w.arm_q()
        self.log.append(w.time, q, w.gripper_gap)
        if self.on_step is not None:
            self.on_step(StepEvent(self.steps, w.time, q, w.gripper_gap, phase))
        return q


def _sample(traj: Trajectory, time_s: float) -> np.ndarray:
    """Position [rad] at ``time_s``: cubic Hermite between samples through (q, qd), clamped to the ends."""
    t = traj.t
    if time_s <= t[0]:
        return traj.q[0].copy()
    if time_s >= t[-1] - TIME_EPS:
        return traj.q[-1].copy()
    i = int(np.searchsorted(t, time_s, side="right") - 1)
    if abs(time_s - t[i]) <= TIME_EPS:
        return traj.q[i].copy()
    h = t[i + 1] - t[i]
    s = (time_s - t[i]) / h
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * traj.q[i] + h10 * h * traj.qd[i] + h01 * traj.q[i + 1] + h11 * h * traj.qd[i + 1]
