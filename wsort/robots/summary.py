"""A robot's facts at a glance (``wsort robots``): DOF, tool, reach, limits, where it stands."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from wsort.robots.spec import RobotSpec


@dataclass(frozen=True)
class RobotSummary:
    """Attributes:
        name: The robot's name.
        dof: Arm joints.
        tool: ``two_finger`` or ``suction``.
        reach_m: From the first joint's axis to the tool frame, arm stretched [m]: the sum of the distances
            between consecutive joint origins and from the last to the tool frame (an upper bound).
        velocity: Competition velocity limits [rad/s] per joint.
        acceleration: Competition acceleration limits [rad/s^2] per joint.
        base_xy: Where the base stands in the cell frame [m].
        description: From robot.yaml.
    """

    name: str
    dof: int
    tool: str
    reach_m: float
    velocity: tuple[float, ...]
    acceleration: tuple[float, ...]
    base_xy: tuple[float, float]
    description: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def summarize(robot: RobotSpec) -> RobotSummary:
    """The summary of a loaded robot (builds its kinematic model once)."""
    from wsort.motion.kinematics import arm_kinematics

    kin = arm_kinematics(robot)
    q = np.zeros(kin.nq)
    pin.forwardKinematics(kin.model, kin.data, q)
    origins = [kin.data.oMi[j].translation.copy() for j in range(1, kin.model.njoints)]
    origins.append(kin.T_tool_to_base(q)[:3, 3])
    reach = float(sum(np.linalg.norm(b - a) for a, b in zip(origins[1:-1], origins[2:], strict=True)))
    T = robot.T_base_to_cell()
    return RobotSummary(robot.name, robot.dof, robot.tool.kind, reach, robot.velocity_limits(),
                        robot.acceleration_limits(), (float(T[0, 3]), float(T[1, 3])), robot.file.description)


__all__ = ["RobotSummary", "summarize"]
