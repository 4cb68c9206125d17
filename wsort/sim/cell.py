"""The simulated cell behind :class:`~wsort.cell.CellInterface`: a SimWorld driven by a Robot.

It exposes only what a real cell could: images, joint and tool readings, motion and tool commands, and
requests for a person (here: the simulator) to put an object somewhere. The captured frame's ground truth is
stripped, so the decision path cannot read it even by accident.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from wsort.camera import Frame
from wsort.cell.interface import CellStopped
from wsort.cell.results import ExecutionResult, StepCallback, ToolReading
from wsort.config import CubePlacement
from wsort.motion.trajectory import Trajectory
from wsort.sim.executor import Robot
from wsort.sim.world import SimCube, SimWorld

SETTLE_STEPS = 24  # physics steps for an object put on the table to come to rest


class SimCell:
    """The simulated cell.

    Args:
        world: The world to drive (the cell does not own it: closing the cell leaves it open for scoring).
        on_step: Called after every physics step (video frames, the contact audit, progress).
        seed: Seed of the yaws at which :meth:`request_placement` puts objects.
    """

    def __init__(self, world: SimWorld, on_step: StepCallback | None = None, seed: int = 0) -> None:
        self._world = world
        self.robot = Robot(world, on_step=on_step)
        self._stopped = False
        self._open = False
        self._placed: list[SimCube] = []
        self._rng = np.random.default_rng(seed)

    # ------------------------------------------------------------------ lifecycle
    def open(self) -> None:
        self._open = True

    def close(self) -> None:
        self._open = False

    def stop(self) -> None:
        self._stopped = True

    def __enter__(self) -> SimCell:
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _check(self) -> None:
        if self._stopped:
            raise CellStopped("the cell was stopped")

    # ------------------------------------------------------------------ readings
    @property
    def time(self) -> float:
        return self._world.time

    def arm_q(self) -> np.ndarray:
        return self._world.arm_q()

    def capture(self) -> Frame:
        return dataclasses.replace(self._world.capture(), truth=())

    def tool_reading(self) -> ToolReading:
        return self.robot.tool_reading()

    def holds(self) -> bool:
        return self.robot.holds()

    # ------------------------------------------------------------------ commands
    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        self._check()
        return self.robot.execute(trajectory)

    def grip(self) -> ToolReading:
        self._check()
        return self.robot.grip()

    def release(self) -> ToolReading:
        self._check()
        return self.robot.release()

    def wait(self, seconds: float) -> None:
        self._check()
        self.robot.hold(seconds)

    def request_placement(self, color: str, xy: tuple[float, float], message: str) -> None:
        """The simulator puts a cube of ``color`` at ``xy`` [m] (at a random yaw, as a person would)."""
        self._check()
        cube = self._world.spawn_cube(CubePlacement(color, float(xy[0]), float(xy[1]),
                                                    float(self._rng.uniform(0, math.pi / 2))))
        self._placed.append(cube)
        self.robot.hold(SETTLE_STEPS * self._world.dt, "hold")

    def request_removal(self, message: str) -> None:
        """The simulator takes away the cube it last put down."""
        if self._placed:
            self._world.remove_cube(self._placed.pop())
