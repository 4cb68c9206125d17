"""The cell as the sorting loop knows it: the interface it drives and everything that interface returns.

A cell may be simulated (:class:`wsort.sim.cell.SimCell`) or real; the loop sees only this interface.
"""

from wsort.cell.interface import CellInterface, CellStopped
from wsort.cell.joint_log import JointLog
from wsort.cell.results import ExecutionResult, StepCallback, StepEvent, ToolReading

__all__ = ["CellInterface", "CellStopped", "ExecutionResult", "JointLog", "StepCallback", "StepEvent", "ToolReading"]
