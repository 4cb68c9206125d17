"""End effectors as data: the two-finger gripper and the suction cup (``tool:`` of a robot.yaml)."""

from typing import Annotated

from pydantic import Field

from wsort.tools.gripper import TwoFingerGripper
from wsort.tools.suction import SuctionCup

Tool = Annotated[TwoFingerGripper | SuctionCup, Field(discriminator="kind")]
"""A robot's tool, told apart by its ``kind``."""

__all__ = ["SuctionCup", "Tool", "TwoFingerGripper"]
