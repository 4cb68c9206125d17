"""Recording what the sorting loop commands a cell: a wrapper around any :class:`~wsort.cell.CellInterface`.

Every trajectory the loop executes and every grip and release is kept with the cell time it started at, so the
run can be exported as the commands a real arm's driver would have been sent (:class:`~wsort.ros.RobotProgram`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from wsort.cell.interface import CellInterface
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.cell.wrapper import CellWrapper
from wsort.motion.trajectory import Trajectory
from wsort.ros.program import Command, RobotProgram, ToolCommand, TrajectoryCommand


class RecordingCell(CellWrapper):
    """A cell that passes every call on to ``inner`` and records the motion and tool commands.

    Args:
        inner: The cell to drive.

    Attributes:
        origin_s: The cell time [s] when recording started: the program's origin.
        commands: Recorded commands, program time from ``origin_s``.
    """

    def __init__(self, inner: CellInterface) -> None:
        super().__init__(inner)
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


__all__ = ["RecordingCell"]
