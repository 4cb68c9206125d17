"""The fastest a robot may be asked to move: its URDF's joint velocity limits and an acceleration cap.

``--vmax``/``--amax`` above these are refused (with the joint named): the arm's servos cannot follow, and in
simulation a cube carried by finger friction is flung across the cell.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from functools import cache
from pathlib import Path

from wsort.errors import InputError
from wsort.robots.spec import RobotSpec

# [rad/s^2] A sane cap, well above the competition's 3 rad/s^2: measured, random seeds 0 and 1 sort cleanly (no
# contact, |qdd| within the limit) at 3.14 rad/s and 20 rad/s^2 (`wsort sort --scenario random --seed S --vmax
# 3.14159 --amax 20`), while 100 rad/s and 1000 rad/s^2 flung a cube to (0.79, -1.85) m (issue 16).
MAX_ACCELERATION = 20.0


@cache
def _urdf_velocities(urdf: Path) -> dict[str, float]:
    """Joint name -> the URDF's ``<limit velocity=...>`` [rad/s] (joints without one are left out)."""
    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError):
        return {}
    out: dict[str, float] = {}
    for joint in root.iter("joint"):
        lim = joint.find("limit")
        if lim is not None and lim.get("velocity") is not None:
            try:
                v = float(lim.get("velocity", ""))
            except ValueError:
                continue
            if math.isfinite(v) and v > 0:
                out[str(joint.get("name"))] = v
    return out


def published_velocity_limits(robot: RobotSpec) -> tuple[float | None, ...]:
    """The URDF's velocity limit [rad/s] of each arm joint (``None`` where it gives none)."""
    table = _urdf_velocities(robot.urdf)
    return tuple(table.get(j) for j in robot.arm_joints)


def check_limits(robot: RobotSpec, velocity: Sequence[float], acceleration: Sequence[float]) -> None:
    """Refuse limits faster than the robot can move.

    Raises:
        InputError: A velocity above the joint's URDF limit (``--vmax``), or an acceleration above
            :data:`MAX_ACCELERATION` (``--amax``); the message names the joint and the bound.
    """
    for name, v, top in zip(robot.arm_joints, velocity, published_velocity_limits(robot), strict=True):
        if top is not None and v > top * (1 + 1e-9):
            raise InputError(f"--vmax: {v:g} rad/s for {name} is above the {robot.name}'s own limit of {top:.4g} rad/s "
                             f"(its URDF)")
    for name, a in zip(robot.arm_joints, acceleration, strict=True):
        if a > MAX_ACCELERATION:
            raise InputError(f"--amax: {a:g} rad/s^2 for {name} is above the cap of {MAX_ACCELERATION:g} rad/s^2 "
                             "(faster, a cube carried by friction is flung)")


__all__ = ["MAX_ACCELERATION", "check_limits", "published_velocity_limits"]
