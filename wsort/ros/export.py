"""Exporting what a run executed as ROS 2 messages: from a recorded run, or from a results folder's joints.csv.

The sampling rate is the simulation's (240 Hz for data/cell.yaml): a planned trajectory is timed by TOPP-RA and
checked against the limits at exactly these samples, and the simulated arm was commanded exactly these set
points, so the exported points are what was executed, the limit check on the way out is the planner's own (no
re-interpolation can overshoot), and a replay reproduces the run step for step. ``rate_hz`` resamples for a
driver that wants fewer points (by the executor's cubic Hermite interpolation) and the limits are checked again
at that rate.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from wsort.cell.joint_log import JointLog
from wsort.config import Cell, load_yaml, to_plain
from wsort.errors import ConfigError, InputError
from wsort.motion.trajectory import Trajectory
from wsort.ros.bag import write_bag
from wsort.ros.checks import LimitUse, check_program_limits, stretch_to_limits
from wsort.ros.driver import load_driver, ros_joint_names
from wsort.ros.messages import RosMessage, program_messages
from wsort.ros.program import RobotProgram, TrajectoryCommand, program_from_joint_log, resample
from wsort.ros.yaml_io import write_program_yaml

RESULTS_FILE = "results.yaml"
JOINTS_FILE = "joints.csv"


@dataclass(frozen=True)
class ExportSummary:
    """What was written.

    Attributes:
        paths: The YAML file and/or bag folder.
        trajectories: JointTrajectory messages.
        tool_commands: Tool messages.
        rate_hz: Sampling rate of the trajectories [Hz].
        limits: The worst use of the velocity and acceleration limits.
        topics: Topic -> message count.
    """

    paths: tuple[Path, ...]
    trajectories: int
    tool_commands: int
    rate_hz: float
    limits: LimitUse
    topics: Mapping[str, int]


def run_metadata(cell: Cell, result: Any, *, planner: str | None, cubes: int | None, source: str) -> dict[str, Any]:
    """wsort's metadata of an export: the run's set-up (what a replay re-creates) and outcome (what it compares).

    Args:
        result: A :class:`~wsort.sim.episode.SortResult` or a results.yaml mapping.
    """
    doc = result.to_yaml() if hasattr(result, "to_yaml") else dict(result)
    if hasattr(result, "to_yaml"):  # a run in this process: its figures unrounded
        doc.update(task_time_s=result.task_time_s, lower_bound_s=result.lower_bound_s,
                   cubes=[{"color": c.color, "final": list(c.final)} for c in result.cubes])
    return {
        "robot": cell.robot.name, "scenario": doc.get("scenario"), "seed": doc.get("seed"), "cubes": cubes,
        "lighting": doc.get("lighting"), "planner": planner, "source": source,
        "sim_rate_hz": cell.sim_rate_hz,
        "limits": {"velocity": list(cell.limits.velocity), "acceleration": list(cell.limits.acceleration)},
        "result": {"success": doc.get("success"), "task_time_s": doc.get("task_time_s"),
                   "lower_bound_s": doc.get("lower_bound_s"),
                   "cubes": [{"color": c["color"], "final": c["final"]} for c in doc.get("cubes", [])]},
    }


def export_program(program: RobotProgram, cell: Cell, *, yaml_path: str | Path | None = None,
                   bag_path: str | Path | None = None, rate_hz: float | None = None, speed: float = 1.0,
                   source: object = "export", header: str = "") -> ExportSummary:
    """Check a program against the cell's limits and write it as YAML and/or a bag.

    Args:
        program: Trajectories in the robot's joint order.
        cell: The cell (its robot's driver and joint names, its limits).
        rate_hz: Resample every trajectory at this rate [Hz] (default: as they are, the simulation rate).
        speed: Play everything at this fraction of the planned speed (a first run on hardware): every time, of
            the trajectories' points and of the commands, divided by it (see :func:`slowed`).
        source: Names the run in a refusal.

    Raises:
        TrajectoryRefused: A trajectory exceeds the limits at its sampling rate; nothing is written.
    """
    if not (0 < speed <= 1):
        raise InputError(f"--speed: expected a fraction of the planned speed in (0, 1], got {speed:g}")
    if speed != 1:
        program = slowed(program, speed)
    rate = float(rate_hz) if rate_hz is not None else cell.sim_rate_hz * speed  # slowed: the grid is stretched too
    if rate_hz is not None:
        if not (0 < rate_hz <= 10 * cell.sim_rate_hz):
            raise InputError(f"--rate: expected a rate in (0, {10 * cell.sim_rate_hz:g}] Hz, got {rate_hz:g}")
        program = RobotProgram(tuple(replace(c, trajectory=resample(c.trajectory, rate_hz))
                                     if isinstance(c, TrajectoryCommand) else c for c in program.commands),
                               program.metadata)
    names = ros_joint_names(cell.robot)
    use = check_program_limits(program, cell.limits.velocity, cell.limits.acceleration, names, source)
    driver = load_driver(cell.robot)
    first = program.trajectories[0].trajectory.start if program.trajectories else None
    meta = to_plain({**dict(program.metadata), "rate_hz": rate, "speed": speed, "driver": driver.driver,
                     "joint_names": list(names), "start_positions": None if first is None else first.tolist()})
    messages = program_messages(program, driver, names, cell.tool.actuation_time)
    paths = []
    if yaml_path is not None:
        paths.append(write_program_yaml(yaml_path, messages, meta, header))
    if bag_path is not None:
        paths.append(write_bag(bag_path, messages, meta))
    return ExportSummary(tuple(paths), len(program.trajectories), len(program.tool_commands), rate, use,
                         _counts(messages))


def slowed(program: RobotProgram, speed: float) -> RobotProgram:
    """The program at ``speed`` (0, 1] of its pace: ``q(t * speed)``, velocities x speed, accelerations x speed^2,
    every command's time / speed (the tool's actuation fits in the longer gaps). The recorded outcome's timing no
    longer applies: the metadata's ``result.task_time_s`` is dropped."""
    cmds = tuple(replace(c, t_s=c.t_s / speed, trajectory=Trajectory(c.trajectory.t / speed, c.trajectory.q,
                                                                     c.trajectory.qd * speed, c.trajectory.qdd * speed**2))
                 if isinstance(c, TrajectoryCommand) else replace(c, t_s=c.t_s / speed) for c in program.commands)
    meta = dict(program.metadata)
    if isinstance(meta.get("result"), dict):
        meta["result"] = {k: v for k, v in meta["result"].items() if k != "task_time_s"}
    return RobotProgram(cmds, meta)


def _counts(messages: Sequence[RosMessage]) -> dict[str, int]:
    out: dict[str, int] = {}
    for m in messages:
        out[m.topic] = out.get(m.topic, 0) + 1
    return out


def program_from_results(source: str | Path, cell: Cell, *, q_start: np.ndarray | None = None,
                         overrides: Mapping[str, Any] | None = None) -> RobotProgram:
    """The program a results folder (results.yaml + joints.csv) or a joints.csv shows.

    The arm's pose before the log's first row is the run's start pose, the capture configuration (``q_start``
    overrides it). A trajectory whose measured positions exceed the limits (the physics' noise while a cube is
    held) is slowed down in time just enough (:func:`~wsort.ros.checks.stretch_to_limits`); the metadata's
    ``stretched`` says how many and by how much. results.yaml (beside joints.csv) gives the scenario, seed, lighting and outcome; ``overrides``
    (scenario, seed, cubes, lighting) replace or supply them.

    Raises:
        InputError: No joints.csv there.
        ConfigError: joints.csv does not match the robot, or results.yaml is invalid.
    """
    p = Path(source)
    csv = p / JOINTS_FILE if p.is_dir() else p
    if not csv.is_file():
        raise InputError(f"{p}: expected a results folder holding {JOINTS_FILE}, or a joints.csv")
    try:
        log = JointLog.read_csv(csv)
    except (ValueError, IndexError, OSError) as exc:
        raise ConfigError(csv, None, f"not a wsort joint log ({exc})") from None
    if log.joint_names != cell.robot.arm_joints:
        raise ConfigError(csv, "header", f"joints {', '.join(log.joint_names)} are not {cell.robot.name}'s arm joints "
                          f"({', '.join(cell.robot.arm_joints)}); give --robot")
    results_path = csv.parent / RESULTS_FILE
    doc: dict[str, Any] = {}
    if results_path.is_file():
        loaded = load_yaml(results_path)
        if not isinstance(loaded, dict) or "scenario" not in loaded:
            raise ConfigError(results_path, None, "expected a wsort sort results file (one run)")
        doc = loaded
    over = {k: v for k, v in (overrides or {}).items() if v is not None}
    n_cubes = over.get("cubes")
    if n_cubes is None and doc.get("scenario") == "random":
        n_cubes = len(doc.get("cubes", []))
    meta = run_metadata(cell, doc, planner=None, cubes=n_cubes, source=str(csv))
    meta.update({k: v for k, v in over.items() if k != "cubes"})
    if q_start is None:
        from wsort.motion.kinematics import arm_kinematics, capture_configuration

        q_start = capture_configuration(cell, arm_kinematics(cell.robot))
    program = program_from_joint_log(log, q_start, 1.0 / cell.sim_rate_hz, cell.tool.actuation_time, meta)
    program, factors = stretch_to_limits(program, cell.limits.velocity, cell.limits.acceleration)
    stretched = [f for f in factors if f > 1.0]
    return RobotProgram(program.commands, {**dict(program.metadata), "stretched": {
        "trajectories": len(stretched), "max_percent": round(100 * (max(stretched) - 1), 4) if stretched else 0.0}})


__all__ = ["JOINTS_FILE", "RESULTS_FILE", "ExportSummary", "export_program", "program_from_results", "run_metadata",
           "slowed"]
