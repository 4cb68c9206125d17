"""The two-finger parallel gripper: geometry, actuation, the yaw symmetry of what it grasps, its "holds" signal.

Fingers are prismatic joints driven together (one servo on the real arm: the simulation gears them). The
pad-to-pad gap ``g`` [m] sets each finger joint to ``sign * (g / 2 + pad_offset)``. A cube is grasped across
two opposite faces, so it is grasped the same every 90 deg of tool yaw; the grasp holds when the fingers stop
on the object (the measured gap is the object's width), not when they close on nothing.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from wsort.config.validate import FileModel

EMPTY_GAP_TOLERANCE = 0.003  # [m] a measured gap this close to the fully closed gap holds nothing
HOLD_GAP_TOLERANCE = 0.004  # [m] a measured gap this close to the object's width holds it squarely
OPEN_GAP_TOLERANCE = 0.003  # [m] a measured gap this close to the open gap (or wider) let go of the object


class TwoFingerGripper(FileModel):
    """``tool:`` of a robot.yaml with ``kind: two_finger``.

    Attributes:
        joints: The two finger joints of the URDF.
        sign: Per finger, the sign of its joint position (opening is positive gap).
        pad_offset: Joint value at zero gap, the inner pad thickness [m].
        open_gap: Pad-to-pad opening while approaching an object [m].
        force: Finger force limit [N].
        speed: Finger speed limit [m/s] per finger.
        actuation_time: Time to close on an object or open to release it [s].
        grasp_depth: How far below the object's top face the tool frame is at a grasp [m].
        reach: How far past the tool frame the fingers or a held object can reach [m] (collision lever bound).
    """

    kind: Literal["two_finger"] = "two_finger"
    joints: tuple[str, str]
    sign: tuple[float, float] = (1.0, -1.0)
    pad_offset: float = Field(0.0, ge=0)
    open_gap: float = Field(gt=0)
    force: float = Field(gt=0)
    speed: float = Field(0.08, gt=0)
    actuation_time: float = Field(ge=0)
    grasp_depth: float = Field(ge=0)
    reach: float = Field(0.07, gt=0)

    @model_validator(mode="after")
    def _signs(self) -> TwoFingerGripper:
        if any(abs(s) != 1.0 for s in self.sign):
            raise ValueError("sign: expected +1 or -1 per finger")
        return self

    @property
    def locked_joints(self) -> tuple[str, ...]:
        """Joints locked out of the arm's kinematic model (they do not move the tool frame)."""
        return self.joints

    @property
    def top_contact_depth(self) -> float:
        """How far into an object's top the tool presses at a grasp [m]: none, the fingers straddle it."""
        return 0.0

    def finger_positions(self, gap: float) -> list[float]:
        """Finger joint positions [m] for a pad-to-pad opening ``gap`` [m]."""
        return [s * (gap / 2 + self.pad_offset) for s in self.sign]

    def lock_positions(self) -> dict[str, float]:
        """Finger joint positions [m] while planning an approach: open."""
        return dict(zip(self.joints, self.finger_positions(self.open_gap), strict=True))

    def yaw_period(self, object_shape: str) -> float | None:
        """Tool yaws [rad] that grasp an object the same repeat with this period (``None``: any yaw).

        A cube is gripped across opposite faces: every 90 deg. A ball or an upright cylinder: any yaw.
        """
        return math.pi / 2 if object_shape == "cube" else None

    def gap_holds(self, gap: float, closed_gap: float, object_width: float) -> bool:
        """Whether a measured gap [m] of the closed fingers means an object is held squarely."""
        if gap <= closed_gap + EMPTY_GAP_TOLERANCE:
            return False
        return abs(gap - object_width) <= HOLD_GAP_TOLERANCE

    def let_go(self, gap_m: float | None, sealed: bool | None) -> bool:
        """Whether a reading after a release says the fingers opened (the measured gap [m] is the open gap)."""
        return gap_m is not None and gap_m >= self.open_gap - OPEN_GAP_TOLERANCE
