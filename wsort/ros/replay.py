"""Replaying a robot program in the simulated cell, open loop, and comparing it with the run that produced it.

The cell is set up as ``wsort sort`` sets it up (the scenario, seed, cube count and lighting of the file's
metadata, or given), the arm placed at rest on the first trajectory's first point (set-up, not timed) and the
tool open. Then every command runs at its time: the arm holds still until a command is due (a command due
while the previous one still runs starts when it ends), a trajectory is tracked one set point per physics step,
a tool action takes the tool's actuation time. No camera, no planning: what the file says, and physics.

The outcome is scored like a sort (where every cube ended, from physics) and timed the same way: task time
from the first motion to the end of the last release, lower bound the slowest joint's bang-bang time between
consecutive tool stops plus the actuation time at each. With the metadata of the producing run, every cube's
final position and the task time are compared with it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wsort.config import Cell, get_scenario
from wsort.errors import ExecutionError, TrajectoryRefused
from wsort.motion.limits import lower_bound
from wsort.motion.trajectory import Trajectory
from wsort.ros.program import Command, RobotProgram, ToolCommand, TrajectoryCommand
from wsort.sim.scoring import CubeScore

GRID_SNAP_S = 1e-9  # [s] a time this close to a physics step is that step (files hold whole nanoseconds)


@dataclass(frozen=True)
class CubeComparison:
    """One cube, replayed against recorded.

    Attributes:
        color: Its colour.
        final: Where the replay left it [m], (x, y, z).
        recorded: Where the producing run left it [m] (``None`` without metadata).
        displacement_mm: |final - recorded| [mm] (``None`` without metadata).
    """

    color: str
    final: tuple[float, float, float]
    recorded: tuple[float, float, float] | None
    displacement_mm: float | None


@dataclass(frozen=True)
class ReplayResult:
    """The outcome of a replay, scored from physics.

    Attributes:
        success: Every cube ended on the pad of its colour.
        task_time_s: From the first motion to the end of the last release [s].
        lower_bound_s: Bang-bang bound between consecutive tool stops plus actuation times [s].
        cubes: Every cube's score.
        comparison: Every cube against the recorded run (same order as ``cubes``).
        recorded_task_time_s: The producing run's task time [s] (``None`` without metadata).
        recorded_lower_bound_s: The producing run's lower bound [s].
        trajectories: Trajectories executed; tool_commands: tool actions.
        late_s: The most a command started after its time [s] (it was due while the previous one still ran).
        step_s: The physics step [s].
        collisions: Contacts of the arm with anything but a held cube (physics audit).
    """

    scenario: str
    seed: int
    lighting: str
    success: bool
    task_time_s: float
    lower_bound_s: float
    cubes: tuple[CubeScore, ...]
    comparison: tuple[CubeComparison, ...]
    recorded_task_time_s: float | None
    recorded_lower_bound_s: float | None
    trajectories: int
    tool_commands: int
    late_s: float
    step_s: float
    collisions: tuple[str, ...] = ()

    @property
    def ratio(self) -> float:
        return self.task_time_s / self.lower_bound_s if self.lower_bound_s > 0 else math.nan

    @property
    def worst_displacement_mm(self) -> float | None:
        d = [c.displacement_mm for c in self.comparison if c.displacement_mm is not None]
        return max(d) if d else None

    @property
    def task_time_difference_s(self) -> float | None:
        return None if self.recorded_task_time_s is None else self.task_time_s - self.recorded_task_time_s

    def to_yaml(self) -> dict[str, Any]:
        return {
            "version": 1, "scenario": self.scenario, "seed": self.seed, "lighting": self.lighting,
            "success": self.success, "task_time_s": round(self.task_time_s, 6),
            "lower_bound_s": round(self.lower_bound_s, 6),
            "ratio": round(self.ratio, 4) if math.isfinite(self.ratio) else None,
            "recorded": {"task_time_s": self.recorded_task_time_s, "lower_bound_s": self.recorded_lower_bound_s},
            "task_time_difference_s": None if self.task_time_difference_s is None else round(self.task_time_difference_s, 6),
            "worst_displacement_mm": None if self.worst_displacement_mm is None else round(self.worst_displacement_mm, 4),
            "trajectories": self.trajectories, "tool_commands": self.tool_commands, "late_s": round(self.late_s, 6),
            "cubes": [{"color": c.color, "final": [round(v, 5) for v in c.final],
                       "recorded": None if c.recorded is None else [round(v, 5) for v in c.recorded],
                       "displacement_mm": None if c.displacement_mm is None else round(c.displacement_mm, 4),
                       "pad": s.pad, "sorted": s.sorted} for c, s in zip(self.comparison, self.cubes, strict=True)],
            "collisions": list(self.collisions),
        }


def replay(program: RobotProgram, cell: Cell, *, scenario: str, seed: int = 0, cubes: int | None = None,
           lighting: str = "neutral", source: object = "replay") -> ReplayResult:
    """Execute ``program`` in a fresh simulated cell and score it.

    Args:
        program: Trajectories in the robot's joint order (checked against limits and joint names beforehand).
        scenario, seed, cubes, lighting: The cell's set-up, as for ``wsort sort``.
        source: Names the file in errors.

    Raises:
        TrajectoryRefused: A trajectory does not start where the arm is (the previous one ended elsewhere).
    """
    from wsort.sim import SimWorld
    from wsort.sim.cell import SimCell
    from wsort.sim.scoring import ContactAudit, score

    scn = get_scenario(cell, scenario)
    trajs = program.trajectories
    if not trajs:
        raise TrajectoryRefused(source, "no trajectory to replay (no trajectory_msgs/msg/JointTrajectory message)")
    with SimWorld(cell, lighting, scn, seed=seed, cubes=cubes) as world:
        audit = ContactAudit(world)
        sim = SimCell(world, on_step=audit)
        world.set_arm(trajs[0].trajectory.start)
        world.tool.reset()
        origin, dt = world.time, world.dt
        stops: list[np.ndarray] = []
        actuations = 0
        t_first: float | None = None
        t_release: float | None = None
        late = 0.0
        n_traj = 0
        with sim:
            for i, cmd in enumerate(on_grid(program, dt).commands):
                due = cmd.t_s - (world.time - origin)
                steps = round(due / dt)
                if steps > 0:
                    sim.wait(steps * dt)
                late = max(late, -due)
                if isinstance(cmd, TrajectoryCommand):
                    if t_first is None:
                        t_first = world.time
                        stops.append(np.asarray(cmd.trajectory.start))
                    try:
                        sim.execute(cmd.trajectory)
                    except ExecutionError as exc:
                        raise TrajectoryRefused(source, f"command {i + 1} (trajectory {n_traj + 1}): {exc}") from None
                    n_traj += 1
                elif isinstance(cmd, ToolCommand):
                    if t_first is None:
                        t_first = world.time
                    stops.append(sim.arm_q())
                    actuations += 1
                    if cmd.action == "grip":
                        sim.grip()
                    else:
                        sim.release()
                        t_release = world.time
        scores = tuple(score(world))
    vmax, amax = np.asarray(cell.limits.velocity), np.asarray(cell.limits.acceleration)
    lb = sum((lower_bound(a, b, vmax, amax) for a, b in itertools.pairwise(stops)), 0.0) + actuations * cell.tool.actuation_time
    task = (t_release - t_first) if (t_release is not None and t_first is not None) else 0.0
    meta = program.metadata
    result = meta.get("result") or {}
    recorded = result.get("cubes") if isinstance(result, Mapping) else None
    return ReplayResult(
        scenario=scenario, seed=seed, lighting=lighting, success=bool(scores) and all(c.sorted for c in scores),
        task_time_s=task, lower_bound_s=lb, cubes=scores, comparison=_compare(scores, recorded),
        recorded_task_time_s=_num(result.get("task_time_s")), recorded_lower_bound_s=_num(result.get("lower_bound_s")),
        trajectories=n_traj, tool_commands=actuations, late_s=late, step_s=dt, collisions=tuple(audit.summary))


def on_grid(program: RobotProgram, dt: float) -> RobotProgram:
    """Times within a nanosecond of a physics step put on it: a file's times are whole nanoseconds, and a sample
    0.5 ns after its step would be interpolated with its predecessor instead of commanded as it is."""
    def snap(t: np.ndarray) -> np.ndarray:
        k = np.round(t / dt)
        return np.where(np.abs(t - k * dt) <= GRID_SNAP_S, k * dt, t)

    cmds: list[Command] = []
    for c in program.commands:
        t_s = float(snap(np.array([c.t_s]))[0])
        if isinstance(c, TrajectoryCommand):
            tr = c.trajectory
            cmds.append(TrajectoryCommand(t_s, Trajectory(snap(tr.t), tr.q, tr.qd, tr.qdd)))
        else:
            cmds.append(ToolCommand(t_s, c.action))
    return RobotProgram(tuple(cmds), program.metadata)


def _num(v: Any) -> float | None:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _compare(scores: Sequence[CubeScore], recorded: Any) -> tuple[CubeComparison, ...]:
    """Each cube against the recorded one at the same place in the scenario's order (the same colour)."""
    rec = list(recorded) if isinstance(recorded, list) and len(recorded) == len(scores) else None
    out = []
    for i, s in enumerate(scores):
        r = rec[i] if rec is not None and rec[i].get("color") == s.color else None
        if r is None:
            out.append(CubeComparison(s.color, s.final, None, None))
            continue
        rf = tuple(float(v) for v in r["final"])
        d = 1000 * float(np.linalg.norm(np.subtract(s.final, rf)))
        out.append(CubeComparison(s.color, s.final, (rf[0], rf[1], rf[2]), d))
    return tuple(out)


__all__ = ["GRID_SNAP_S", "CubeComparison", "ReplayResult", "on_grid", "replay"]
