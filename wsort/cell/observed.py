"""A cell whose images, motions and tool actions are also reported to observers (recordings, videos).

:class:`ObservedCell` wraps any :class:`~wsort.cell.interface.CellInterface` and behaves exactly like it; each
observer sees what the loop sent and received through the interface, nothing else.
"""

from __future__ import annotations

from collections.abc import Sequence

from wsort.camera import Frame
from wsort.cell.interface import CellInterface
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.cell.wrapper import CellWrapper
from wsort.motion.trajectory import Trajectory


class CellObserver:
    """Called by an :class:`ObservedCell`; every method does nothing unless overridden. Times [s] are the cell's."""

    def on_capture(self, frame: Frame, t: float) -> None:
        """An image was taken at ``t``."""

    def on_execute(self, trajectory: Trajectory, t: float) -> None:
        """A trajectory starts at ``t``."""

    def on_executed(self, result: ExecutionResult, t: float) -> None:
        """The trajectory just executed ended at ``t``."""

    def on_tool(self, action: str, reading: ToolReading, t: float) -> None:
        """The tool finished ``action`` (``"grip"`` or ``"release"``) at ``t``, reading ``reading``."""


class ObservedCell(CellWrapper):
    """``inner`` with every capture, motion and tool action also sent to ``observers``."""

    def __init__(self, inner: CellInterface, observers: Sequence[CellObserver]) -> None:
        super().__init__(inner)
        self.observers = tuple(observers)

    def capture(self) -> Frame:
        frame = self.inner.capture()
        for o in self.observers:
            o.on_capture(frame, self.inner.time)
        return frame

    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        for o in self.observers:
            o.on_execute(trajectory, self.inner.time)
        result = self.inner.execute(trajectory)
        for o in self.observers:
            o.on_executed(result, self.inner.time)
        return result

    def grip(self) -> ToolReading:
        reading = self.inner.grip()
        for o in self.observers:
            o.on_tool("grip", reading, self.inner.time)
        return reading

    def release(self) -> ToolReading:
        reading = self.inner.release()
        for o in self.observers:
            o.on_tool("release", reading, self.inner.time)
        return reading


__all__ = ["CellObserver", "ObservedCell"]
