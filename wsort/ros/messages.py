"""ROS 2 messages of a robot program, as plain data in the layout of ``ros2 topic pub``'s message syntax.

Each message is a mapping of its fields (nested messages as mappings, arrays as lists, a ``builtin_interfaces``
duration as ``{sec, nanosec}``): exactly what ``ros2 topic pub TOPIC TYPE "<YAML>"`` takes. A trajectory is a
``trajectory_msgs/msg/JointTrajectory`` with a zero ``header.stamp`` (a joint_trajectory_controller starts it on
receipt); each message is published at its time ``t_ns`` [ns] from the program's origin.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from wsort.motion.trajectory import Trajectory
from wsort.ros.checks import check_joint_names
from wsort.ros.driver import BOOL, FLOAT64_ARRAY, JOINT_SINGLE_COMMAND, JOINT_TRAJECTORY, RosDriver
from wsort.ros.program import Command, RobotProgram, ToolCommand, TrajectoryCommand, joint_order

NS = 1_000_000_000  # nanoseconds per second
MESSAGE_TYPES = (JOINT_TRAJECTORY, JOINT_SINGLE_COMMAND, BOOL, FLOAT64_ARRAY)


@dataclass(frozen=True)
class RosMessage:
    """One message to publish.

    Attributes:
        topic: e.g. ``/wx250s/arm_controller/joint_trajectory``.
        type: e.g. ``trajectory_msgs/msg/JointTrajectory``.
        t_ns: When to publish it [ns] from the program's origin.
        msg: Its fields, as ``ros2 topic pub`` takes them.
    """

    topic: str
    type: str
    t_ns: int
    msg: Mapping[str, Any]


def duration(t_s: float) -> dict[str, int]:
    """A ``builtin_interfaces/msg/Duration`` of ``t_s`` [s] >= 0, rounded to the nanosecond."""
    ns = round(t_s * NS)
    return {"sec": ns // NS, "nanosec": ns % NS}


def seconds(d: Mapping[str, Any]) -> float:
    """[s] of a ``{sec, nanosec}`` duration."""
    return int(d.get("sec", 0)) + int(d.get("nanosec", 0)) / NS


def trajectory_message(traj: Trajectory, joint_names: Sequence[str]) -> dict[str, Any]:
    """A ``trajectory_msgs/msg/JointTrajectory``: every sample a point with positions [rad], velocities [rad/s],
    accelerations [rad/s^2] and its ``time_from_start``."""
    points = [{"positions": traj.q[k].tolist(), "velocities": traj.qd[k].tolist(),
               "accelerations": traj.qdd[k].tolist(), "effort": [], "time_from_start": duration(float(traj.t[k]))}
              for k in range(len(traj.t))]
    return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": list(joint_names),
            "points": points}


def tool_message(driver: RosDriver, grip: bool, actuation_s: float) -> dict[str, Any]:
    """The tool's command as the driver takes it (see :class:`~wsort.ros.driver.ToolTopic`); a trajectory of the
    tool's joint reaches its value in the tool's actuation time ``actuation_s`` [s]."""
    tool = driver.tool
    value = tool.grip if grip else tool.release
    if tool.type == JOINT_TRAJECTORY:
        point = {"positions": [float(value)], "velocities": [], "accelerations": [], "effort": [],
                 "time_from_start": duration(actuation_s)}
        return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": [tool.name],
                "points": [point]}
    if tool.type == JOINT_SINGLE_COMMAND:
        return {"name": tool.name, "cmd": float(value)}
    if tool.type == BOOL:
        return {"data": bool(grip)}
    return {"layout": {"dim": [], "data_offset": 0}, "data": [float(value)]}


def program_messages(program: RobotProgram, driver: RosDriver, joint_names: Sequence[str],
                     actuation_s: float) -> list[RosMessage]:
    """The program's commands as messages, in order.

    Args:
        program: Trajectories in the robot's joint order.
        driver: Topics and tool values.
        joint_names: The driver's names of the arm joints, in the robot's order.
        actuation_s: The tool's actuation time [s].
    """
    out = []
    for c in program.commands:
        t_ns = round(c.t_s * NS)
        if isinstance(c, TrajectoryCommand):
            out.append(RosMessage(driver.trajectory_topic, JOINT_TRAJECTORY, t_ns,
                                  trajectory_message(c.trajectory, joint_names)))
        else:
            out.append(RosMessage(driver.tool.topic, driver.tool.type, t_ns, tool_message(driver, c.action == "grip", actuation_s)))
    return out


def messages_program(messages: Sequence[RosMessage], driver: RosDriver, joint_names: Sequence[str], robot: str,
                     source: object, metadata: Mapping[str, Any] | None = None) -> RobotProgram:
    """The program that messages command, by publication time: the tool commands the driver takes (its tool topic
    and type) and every other JointTrajectory (any topic: the arm's).

    Args:
        joint_names: The driver's names of the robot's arm joints, in the robot's order.
        robot: The robot's name, for messages.

    Raises:
        TrajectoryRefused: A trajectory names joints the robot does not have (or lacks some).
        ConfigError: A message lacks a field wsort needs (named).
    """
    from wsort.errors import ConfigError

    commands: list[Command] = []
    t_first: int | None = None
    for i, m in enumerate(sorted(messages, key=lambda m: m.t_ns)):
        where = f"messages[{i}] ({m.topic})"
        if t_first is None:
            t_first = m.t_ns
        t_s = m.t_ns / NS
        if m.topic == driver.tool.topic and m.type == driver.tool.type:
            try:
                grip = _grips(m.msg, driver)
            except (KeyError, TypeError, ValueError, IndexError):
                raise ConfigError(source, f"{where}.msg", f"not a {m.type} message as {driver.tool.topic} takes it") from None
            if grip is not None:
                commands.append(ToolCommand(t_s, "grip" if grip else "release"))
        elif m.type == JOINT_TRAJECTORY:
            names = [str(n) for n in m.msg.get("joint_names", [])]
            check_joint_names(names, joint_names, f"{source}: {where}", robot)
            commands.append(TrajectoryCommand(t_s, _trajectory(m.msg, joint_order(names, joint_names), source, where)))
    return RobotProgram(tuple(commands), dict(metadata or {}))


def _grips(msg: Mapping[str, Any], driver: RosDriver) -> bool | None:
    """Whether a tool message grips (``None``: a message for another joint)."""
    tool = driver.tool
    if tool.type == JOINT_TRAJECTORY:
        if list(msg["joint_names"]) != [tool.name]:
            return None
        value = float(msg["points"][-1]["positions"][0])
    elif tool.type == JOINT_SINGLE_COMMAND:
        if msg["name"] != tool.name:
            return None
        value = float(msg["cmd"])
    elif tool.type == BOOL:
        return bool(msg["data"])
    else:
        value = float(msg["data"][0])
    return abs(value - tool.grip) < abs(value - tool.release)


def _trajectory(msg: Mapping[str, Any], order: list[int], source: object, where: str) -> Trajectory:
    """A JointTrajectory's points as a :class:`Trajectory` in the robot's joint order (velocities and
    accelerations by differences where the message has none)."""
    from wsort.errors import ConfigError
    from wsort.ros.program import differences

    points = msg.get("points") or []
    if len(points) < 1:
        raise ConfigError(source, f"{where}.msg.points", "expected at least one point")
    try:
        t = np.array([seconds(p["time_from_start"]) for p in points])
        q = np.array([[float(v) for v in p["positions"]] for p in points])[:, order]
        has_v = all(len(p.get("velocities") or []) == len(order) for p in points)
        has_a = all(len(p.get("accelerations") or []) == len(order) for p in points)
        qd = np.array([[float(v) for v in p["velocities"]] for p in points])[:, order] if has_v else None
        qdd = np.array([[float(v) for v in p["accelerations"]] for p in points])[:, order] if has_a else None
    except (KeyError, TypeError, ValueError, IndexError):
        raise ConfigError(source, f"{where}.msg.points", f"expected positions (and velocities, accelerations) of "
                          f"{len(order)} joints and a time_from_start in every point") from None
    if np.any(np.diff(t) <= 0):
        raise ConfigError(source, f"{where}.msg.points", "time_from_start must increase from point to point")
    if t[0] > 0:  # a controller starts the trajectory at t = 0 from where the arm is: the first point is its start
        t = t - t[0]
    if qd is None or qdd is None:
        fd_v, fd_a = differences(t, q)
        qd = fd_v if qd is None else qd
        qdd = fd_a if qdd is None else qdd
    return Trajectory(t, q, qd, qdd)


__all__ = ["MESSAGE_TYPES", "NS", "RosMessage", "duration", "messages_program", "program_messages", "seconds",
           "tool_message", "trajectory_message"]
