"""The small interface the sorting loop drives: what a cell can do, simulated or real.

The decision path (capture -> detect -> calibrate -> plan -> act) sees the world only through this
protocol: images, the arm's own joint readings and the gripper's. Ground truth is not part of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

from wsort.camera import Frame
from wsort.motion.trajectory import Trajectory

if TYPE_CHECKING:
    from wsort.robot import ExecutionResult


class CellInterface(Protocol):
    """A sorting cell: one arm with a gripper and a wrist camera."""

    @property
    def time(self) -> float:
        """The cell's clock [s] (simulated time in simulation)."""
        ...

    def arm_q(self) -> np.ndarray:
        """Measured arm joint positions [rad]."""
        ...

    def capture(self) -> Frame:
        """An image from the wrist camera, with the camera's pose from the arm's joint readings."""
        ...

    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        """Track a timed trajectory to its end."""
        ...

    def close_gripper(self) -> float:
        """Close the fingers under the force limit (takes the actuation time); returns the measured gap [m]."""
        ...

    def open_gripper(self) -> float:
        """Open the fingers (takes the actuation time); returns the measured gap [m]."""
        ...

    def grasp_holds(self) -> bool:
        """Whether the fingers stopped on a cube (from the finger position reading alone)."""
        ...

    def wait(self, seconds: float) -> None:
        """Hold still for ``seconds``."""
        ...
