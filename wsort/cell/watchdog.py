"""A per-command timeout around any cell: a cell that stops answering is stopped, and the loop told so.

Each command runs in a short-lived worker thread while the caller waits at most the timeout (plus, for a
motion or a wait, a multiple of its own duration). When the cell does not answer in time,
:meth:`~wsort.cell.interface.CellInterface.stop` is called and :class:`CellTimeout` (a
:class:`~wsort.cell.interface.CellStopped`) is raised; every later command raises it at once. The cell
itself is never left running a command behind the caller's back: the worker is given a short grace period
to notice the stop.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from wsort.camera import Frame
from wsort.cell.interface import CellInterface, CellStopped
from wsort.cell.results import ExecutionResult, ToolReading
from wsort.cell.wrapper import CellWrapper
from wsort.motion.trajectory import Trajectory

T = TypeVar("T")

DEFAULT_COMMAND_TIMEOUT_S = 120.0  # [s] real time: a loaded 2-core host runs physics at ~1/3 of real time at worst
DURATION_FACTOR = 10.0  # a motion or wait of d [s] (cell time) may take up to timeout + 10 d of real time
STOP_GRACE_S = 5.0  # [s] real time the hung command is given to notice the stop


class CellTimeout(CellStopped):
    """The cell did not answer a command in time; it was stopped."""


class WatchdogCell(CellWrapper):
    """``cell`` with a real-time limit on every command.

    Args:
        cell: The cell to watch.
        timeout_s: Real time [s] a command may take (beyond ``DURATION_FACTOR`` x its own duration).
    """

    def __init__(self, cell: CellInterface, timeout_s: float) -> None:
        if not timeout_s > 0:
            raise ValueError(f"timeout_s must be > 0, got {timeout_s}")
        super().__init__(cell)
        self.cell = cell
        self.timeout_s = float(timeout_s)
        self._dead: str | None = None

    def _call(self, name: str, fn: Callable[..., T], *args: Any, duration_s: float = 0.0) -> T:
        if self._dead is not None:
            raise CellTimeout(self._dead)
        box: dict[str, Any] = {}

        def work() -> None:
            try:
                box["value"] = fn(*args)
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread as it is
                box["error"] = exc

        limit = self.timeout_s + DURATION_FACTOR * max(0.0, duration_s)
        worker = threading.Thread(target=work, name=f"wsort-cell-{name}", daemon=True)
        worker.start()
        worker.join(limit)
        if worker.is_alive():
            self._dead = f"the cell did not answer {name} within {limit:.1f} s of real time; it was stopped"
            self.cell.stop()
            worker.join(STOP_GRACE_S)
            raise CellTimeout(self._dead)
        if "error" in box:
            raise box["error"]
        return box["value"]  # type: ignore[no-any-return]

    # ------------------------------------------------------------------ lifecycle
    def open(self) -> None:
        self._call("open", self.cell.open)

    # ------------------------------------------------------------------ readings (close, stop, time: passed on)
    def arm_q(self) -> np.ndarray:
        return self._call("arm_q", self.cell.arm_q)

    def capture(self) -> Frame:
        return self._call("capture", self.cell.capture)

    def tool_reading(self) -> ToolReading:
        return self._call("tool_reading", self.cell.tool_reading)

    def holds(self) -> bool:
        return self._call("holds", self.cell.holds)

    # ------------------------------------------------------------------ commands
    def execute(self, trajectory: Trajectory) -> ExecutionResult:
        return self._call("execute", self.cell.execute, trajectory, duration_s=trajectory.duration)

    def grip(self) -> ToolReading:
        return self._call("grip", self.cell.grip, duration_s=1.0)

    def release(self) -> ToolReading:
        return self._call("release", self.cell.release, duration_s=1.0)

    def wait(self, seconds: float) -> None:
        self._call("wait", self.cell.wait, seconds, duration_s=seconds)

    def request_placement(self, color: str, xy: tuple[float, float], message: str) -> None:
        self._call("request_placement", self.cell.request_placement, color, xy, message)

    def request_removal(self, message: str) -> None:
        self._call("request_removal", self.cell.request_removal, message)


def with_timeout(cell: CellInterface, timeout_s: float | None) -> CellInterface:
    """``cell`` behind a :class:`WatchdogCell` (``timeout_s`` ``None``: ``cell`` itself)."""
    if timeout_s is None or isinstance(cell, WatchdogCell):
        return cell
    return WatchdogCell(cell, timeout_s)


__all__ = ["CellTimeout", "WatchdogCell", "with_timeout"]
