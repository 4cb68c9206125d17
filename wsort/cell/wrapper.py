"""A cell that passes every call on to another: the base of the cells that watch, record or disturb one.

Subclasses override only the calls they change (:class:`~wsort.cell.observed.ObservedCell` sends captures,
motions and tool actions to observers; :class:`~wsort.ros.recorder.RecordingCell` records the commands).
"""

from __future__ import annotations

import numpy as np

from wsort.camera import Frame
from wsort.cell.interface import CellInterface
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.motion.trajectory import Trajectory


class CellWrapper:
    """Every :class:`~wsort.cell.CellInterface` call forwarded to ``inner``.

    Args:
        inner: The cell to drive.
    """

    def __init__(self, inner: CellInterface) -> None:
        self.inner = inner

    def open(self) -> None:
        self.inner.open()

    def close(self) -> None:
        self.inner.close()

    def stop(self) -> None:
        self.inner.stop()

    def __enter__(self) -> CellWrapper:
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def time(self) -> float:
        return self.inner.time

    def arm_q(self) -> np.ndarray:
        return self.inner.arm_q()

    def capture(self) -> Frame:
        return self.inner.capture()

    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        return self.inner.execute(trajectory)

    def grip(self) -> ToolReading:
        return self.inner.grip()

    def release(self) -> ToolReading:
        return self.inner.release()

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


__all__ = ["CellWrapper"]
