"""Executing timed trajectories and the gripper in the physics world.

:class:`Robot` tracks a :class:`~wsort.motion.trajectory.Trajectory` with PyBullet's joint position control,
one set point per physics step (240 Hz), and closes and opens the gripper under its force limit: a cube
is carried by finger friction alone, never welded to the gripper or teleported. Every step is logged in a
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

Grasp checks. :meth:`Robot.grasp_holds` uses proprioception only (the measured finger gap), as a real
arm could. The ground-truth helpers :func:`contacts`, :func:`cube_in_tool`, :func:`cube_on_pad` and
:func:`inside_margin` read the simulator and are for tests and scoring only.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wsort.config import atomic_write_text
from wsort.errors import ExecutionError
from wsort.motion.trajectory import Trajectory
from wsort.sim.world import SimWorld

log = logging.getLogger(__name__)

START_TOLERANCE = 1e-3  # [rad] a trajectory must start this close (max-norm) to the measured arm position
TIME_EPS = 1e-9  # [s] slack when comparing sample times
EMPTY_GAP_TOLERANCE = 0.003  # [m] a measured gap this close to the fully closed gap holds nothing
HOLD_GAP_TOLERANCE = 0.004  # [m] a measured gap this close to the cube edge holds a cube


@dataclass(frozen=True)
class ExecutionResult:
    """What tracking one trajectory in physics did.

    Attributes:
        duration_s: Simulated time the move took [s] (whole steps; >= the trajectory's duration).
        steps: Physics steps taken.
        start_time_s: World time at the start [s].
        max_tracking_error_rad: Max over steps and joints of |measured q - q(t)| [rad].
        max_tracking_error_per_joint_rad: The same per arm joint [rad], shape (n,).
        final_error_rad: Max over joints of |measured q - final q| after the last step [rad].
        max_velocity_rad_s: Max over steps of the measured |qd| per joint [rad/s] (first differences of q).
    """

    duration_s: float
    steps: int
    start_time_s: float
    max_tracking_error_rad: float
    max_tracking_error_per_joint_rad: tuple[float, ...]
    final_error_rad: float
    max_velocity_rad_s: tuple[float, ...]


@dataclass(frozen=True)
class StepEvent:
    """One physics step, as reported to a step callback.

    Attributes:
        step: Steps taken by this robot so far (1 after the first).
        time_s: World time after the step [s].
        q: Measured arm joint positions [rad], shape (n,).
        gripper_m: Commanded pad-to-pad opening [m].
        phase: ``"move"``, ``"close"``, ``"open"`` or ``"hold"``.
    """

    step: int
    time_s: float
    q: np.ndarray
    gripper_m: float
    phase: str


StepCallback = Callable[[StepEvent], None]


class JointLog:
    """Executed joint positions, one row per physics step: time [s], measured arm q [rad], gripper [m].

    Args:
        joint_names: Arm joint names, the CSV column headers between ``t`` and ``gripper``.
    """

    def __init__(self, joint_names: Sequence[str]) -> None:
        self.joint_names = tuple(joint_names)
        self._t: list[float] = []
        self._q: list[np.ndarray] = []
        self._gripper: list[float] = []

    def append(self, t: float, q: np.ndarray, gripper: float) -> None:
        """Add a row: time [s], measured arm q [rad] shape (n,), commanded opening [m]."""
        if len(q) != len(self.joint_names):
            raise ValueError(f"expected {len(self.joint_names)} joint positions, got {len(q)}")
        self._t.append(float(t))
        self._q.append(np.array(q, dtype=float))
        self._gripper.append(float(gripper))

    def __len__(self) -> int:
        return len(self._t)

    @property
    def t(self) -> np.ndarray:
        """Times [s], shape (N,)."""
        return np.array(self._t)

    @property
    def q(self) -> np.ndarray:
        """Measured arm joint positions [rad], shape (N, n)."""
        return np.array(self._q).reshape(len(self._q), len(self.joint_names))

    @property
    def gripper(self) -> np.ndarray:
        """Commanded pad-to-pad openings [m], shape (N,)."""
        return np.array(self._gripper)

    def finite_differences(self) -> tuple[np.ndarray, np.ndarray]:
        """Velocity and acceleration of the logged positions by first and second differences.

        Returns:
            qd [rad/s] shape (N-1, n) and qdd [rad/s^2] shape (N-2, n); the time step is taken from the log
            (uniform at the simulation rate).
        """
        t, q = self.t, self.q
        if len(t) < 3:
            n = len(self.joint_names)
            return np.zeros((max(len(t) - 1, 0), n)), np.zeros((0, n))
        dt = float(np.median(np.diff(t)))
        return np.diff(q, axis=0) / dt, np.diff(q, n=2, axis=0) / dt**2

    def to_csv(self) -> str:
        """The log as CSV text, header ``t,<arm joint names...>,gripper``."""
        lines = [",".join(("t", *self.joint_names, "gripper"))]
        for t, q, g in zip(self._t, self._q, self._gripper, strict=True):
            lines.append(",".join([f"{t:.6f}", *(f"{v:.10f}" for v in q), f"{g:.6f}"]))
        return "\n".join(lines) + "\n"

    def write_csv(self, path: str | Path) -> Path:
        """Write the CSV atomically (temporary file and rename)."""
        return atomic_write_text(path, self.to_csv())

    @classmethod
    def read_csv(cls, path: str | Path) -> JointLog:
        """Read a log written by :meth:`write_csv`."""
        lines = Path(path).read_text(encoding="utf-8").splitlines()
        header = lines[0].split(",")
        if len(header) < 3 or header[0] != "t" or header[-1] != "gripper":
            raise ValueError(f"{path}: expected a header t,<joints...>,gripper, got {lines[0]!r}")
        out = cls(header[1:-1])
        for line in lines[1:]:
            vals = [float(v) for v in line.split(",")]
            out.append(vals[0], np.array(vals[1:-1]), vals[-1])
        return out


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
        self.log = log if log is not None else JointLog(world.cell.robot.arm_joints)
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

    # ------------------------------------------------------------------ gripper
    def close_gripper(self) -> float:
        """Close the fingers under the force limit for the configured actuation time (the arm holds still).

        The fingers are commanded to the fully closed gap, so on a cube they squeeze it with the force limit.

        Returns:
            The measured pad-to-pad opening [m] at the end.
        """
        self.world.set_gripper(self.world.closed_gap)
        self.hold(self.world.cell.gripper.actuation_time, "close")
        return self.world.finger_gap()

    def open_gripper(self, gap: float | None = None) -> float:
        """Open the fingers (default: the configured open gap [m]) for the actuation time, the arm still.

        Returns:
            The measured pad-to-pad opening [m] at the end.
        """
        self.world.set_gripper(self.world.cell.gripper.open_gap if gap is None else gap)
        self.hold(self.world.cell.gripper.actuation_time, "open")
        return self.world.finger_gap()

    def grasp_holds(self) -> bool:
        """Whether the closed gripper holds a cube, from the measured finger gap alone.

        Fully closed (within :data:`EMPTY_GAP_TOLERANCE`) holds nothing; a gap within
        :data:`HOLD_GAP_TOLERANCE` of the cube edge holds a cube squarely. Anything else (open gripper,
        a cube caught on its corners) is not a hold.
        """
        w = self.world
        gap = w.finger_gap()
        if w.gripper_gap > w.closed_gap + TIME_EPS or gap <= w.closed_gap + EMPTY_GAP_TOLERANCE:
            return False
        return abs(gap - w.cell.cube.edge) <= HOLD_GAP_TOLERANCE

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
