"""The simulated cell behind :class:`~wsort.cellapi.CellInterface`: a SimWorld driven by a Robot."""

from __future__ import annotations

import numpy as np

from wsort.camera import Frame
from wsort.motion.trajectory import Trajectory
from wsort.robot import ExecutionResult, Robot, StepCallback
from wsort.sim.world import SimWorld


class SimCell:
    """Exposes only what a real cell could: images, joint and gripper readings, motion commands.

    The captured frame's ground truth is stripped, so the decision path cannot read it even by accident.
    """

    def __init__(self, world: SimWorld, on_step: StepCallback | None = None) -> None:
        self._world = world
        self.robot = Robot(world, on_step=on_step)

    @property
    def time(self) -> float:
        return self._world.time

    def arm_q(self) -> np.ndarray:
        return self._world.arm_q()

    def capture(self) -> Frame:
        import dataclasses

        return dataclasses.replace(self._world.capture(), truth=())

    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        return self.robot.execute(trajectory)

    def close_gripper(self) -> float:
        return self.robot.close_gripper()

    def open_gripper(self) -> float:
        return self.robot.open_gripper()

    def grasp_holds(self) -> bool:
        return self.robot.grasp_holds()

    def wait(self, seconds: float) -> None:
        self.robot.hold(seconds)
