"""The interface the sorting loop drives: what a cell can do, simulated or real.

The decision path (capture -> detect -> calibrate -> plan -> act) sees the world only through this
protocol: images, the arm's own joint readings and its tool's. Ground truth is not part of it.

Lifecycle: a cell is opened before use and closed after (``with cell:``); :meth:`CellInterface.stop`
asks it to stop at the next safe point (from another thread, a signal handler or a fault), after which
every motion or tool command raises :class:`CellStopped`.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from wsort.camera import Frame
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.errors import WsortError
from wsort.motion.trajectory import Trajectory


class CellStopped(WsortError):
    """The cell was asked to stop; no further motion or tool command is carried out."""


@runtime_checkable
class CellInterface(Protocol):
    """A sorting cell: one arm with a tool (gripper or suction cup) and a wrist camera."""

    def open(self) -> None:
        """Make the cell ready (connect, power the arm); idempotent."""
        ...

    def close(self) -> None:
        """Release the cell's resources; idempotent."""
        ...

    def stop(self) -> None:
        """Stop at the next safe point: the arm holds where it is and later commands raise CellStopped."""
        ...

    def __enter__(self) -> CellInterface: ...

    def __exit__(self, *exc: object) -> None: ...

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

    def grip(self) -> ToolReading:
        """Close the fingers or switch the vacuum on (takes the tool's actuation time)."""
        ...

    def release(self) -> ToolReading:
        """Open the fingers or switch the vacuum off (takes the tool's actuation time)."""
        ...

    def tool_reading(self) -> ToolReading:
        """The tool's own sensor now: finger gap, or vacuum seal."""
        ...

    def holds(self) -> bool:
        """Whether the tool holds an object, from its own sensor alone (finger gap, vacuum seal)."""
        ...

    def wait(self, seconds: float) -> None:
        """Hold still for ``seconds``."""
        ...

    def request_placement(self, color: str, xy: tuple[float, float], message: str) -> None:
        """Ask for an object of ``color`` to be put at ``xy`` [m] on the table (calibration). In simulation
        the cell places it; on a real rig a person does, prompted with ``message``."""
        ...

    def request_removal(self, message: str) -> None:
        """Ask for the object put there by :meth:`request_placement` to be taken away again."""
        ...


__all__ = ["CellInterface", "CellStopped"]
