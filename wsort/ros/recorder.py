"""Recording what the sorting loop commands a cell: a wrapper around any :class:`~wsort.cell.CellInterface`.

Every trajectory the loop executes and every grip and release is kept with the cell time it started at, so the
run can be exported as the commands a real arm's driver would have been sent (:class:`~wsort.ros.RobotProgram`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from wsort.camera import Frame
from wsort.cell.interface import CellInterface
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.motion.trajectory import Trajectory
from wsort.ros.program import Command, RobotProgram, ToolCommand, TrajectoryCommand


class RecordingCell:
    """A cell that passes every call on to ``inner`` and records the motion and tool commands.

    Args:
        inner: The cell to drive.

    Attributes:
        origin_s: The cell time [s] when recording started: the program's origin.
        commands: Recorded commands, program time from ``origin_s``.
    """

    def __init__(self, inner: CellInterface) -> None:
        self.inner = inner
        self.origin_s = inner.time
        self.commands: list[Command] = []

    def program(self, metadata: Mapping[str, Any] | None = None) -> RobotProgram:
        """What was recorded so far."""
        return RobotProgram(tuple(self.commands), dict(metadata or {}))

    def _now(self) -> float:
        return self.inner.time - self.origin_s

    # ------------------------------------------------------------------ recorded commands
    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        t = self._now()
        result = self.inner.execute(trajectory)
        self.commands.append(TrajectoryCommand(t, trajectory))
        return result

    def grip(self) -> ToolReading:
        self.commands.append(ToolCommand(self._now(), "grip"))
        return self.inner.grip()

    def release(self) -> ToolReading:
        self.commands.append(ToolCommand(self._now(), "release"))
        return self.inner.release()

    # ------------------------------------------------------------------ passed on
    def open(self) -> None:
        self.inner.open()

    def close(self) -> None:
        self.inner.close()

    def stop(self) -> None:
        self.inner.stop()

    def __enter__(self) -> RecordingCell:
        self.inner.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.inner.close()

    @property
    def time(self) -> float:
        return self.inner.time

    def arm_q(self) -> np.ndarray:
        return self.inner.arm_q()

    def capture(self) -> Frame:
        return self.inner.capture()

    def tool_reading(self) -> ToolReading:
        return self.inner.tool_reading()

    def holds(self) -> bool:
        return self.inner.holds()

    def wait(self, seconds: float) -> None:
        self.inner.wait(seconds)

    def request_placement(self, color: str, xy: tuple[float, float], message: str) -> None:
        self.inner.request_placement(color, xy, message)

    def request_removal(self, message: str) -> None:
        self.inner.request_removal(message)


__all__ = ["RecordingCell"]
