"""The executed joint log: one row per control step, as measured by the cell (``joints.csv``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from wsort.config import atomic_write_text


def tool_column(cell: Any) -> str:
    """The last column of a cell's joint log: ``gripper`` (commanded opening [m]) or ``vacuum`` (1 on, 0 off)."""
    return "vacuum" if cell.robot.tool.kind == "suction" else "gripper"


class JointLog:
    """Executed joint positions, one row per control step: time [s], measured arm q [rad], the tool's command
    (a gripper's commanded opening [m], or a suction cup's vacuum, 1 on and 0 off).

    Args:
        joint_names: Arm joint names, the CSV column headers between ``t`` and the tool's column.
        tool: The tool's column: ``gripper`` or ``vacuum``.
    """

    def __init__(self, joint_names: Sequence[str], tool: str = "gripper") -> None:
        self.joint_names = tuple(joint_names)
        self.tool = tool
        self._t: list[float] = []
        self._q: list[np.ndarray] = []
        self._gripper: list[float] = []

    def append(self, t: float, q: np.ndarray, gripper: float) -> None:
        """Add a row: time [s], measured arm q [rad] shape (n,), commanded opening [m]."""
        if len(q) != len(self.joint_names):
            raise ValueError(f"expected {len(self.joint_names)} joint positions, got {len(q)}")
        self._t.append(float(t))
        self._q.append(np.array(q, dtype=float))
        self._gripper.append(float(gripper))

    def __len__(self) -> int:
        return len(self._t)

    @property
    def t(self) -> np.ndarray:
        """Times [s], shape (N,)."""
        return np.array(self._t)

    @property
    def q(self) -> np.ndarray:
        """Measured arm joint positions [rad], shape (N, n)."""
        return np.array(self._q).reshape(len(self._q), len(self.joint_names))

    @property
    def gripper(self) -> np.ndarray:
        """Commanded pad-to-pad openings [m], shape (N,)."""
        return np.array(self._gripper)

    def finite_differences(self) -> tuple[np.ndarray, np.ndarray]:
        """Velocity and acceleration of the logged positions by first and second differences.

        Returns:
            qd [rad/s] shape (N-1, n) and qdd [rad/s^2] shape (N-2, n); the time step is taken from the log
            (uniform at the simulation rate).
        """
        t, q = self.t, self.q
        if len(t) < 3:
            n = len(self.joint_names)
            return np.zeros((max(len(t) - 1, 0), n)), np.zeros((0, n))
        dt = float(np.median(np.diff(t)))
        return np.diff(q, axis=0) / dt, np.diff(q, n=2, axis=0) / dt**2

    def to_csv(self) -> str:
        """The log as CSV text, header ``t,<arm joint names...>,gripper``."""
        lines = [",".join(("t", *self.joint_names, self.tool))]
        for t, q, g in zip(self._t, self._q, self._gripper, strict=True):
            lines.append(",".join([f"{t:.6f}", *(f"{v:.10f}" for v in q), f"{g:.6f}"]))
        return "\n".join(lines) + "\n"

    def write_csv(self, path: str | Path) -> Path:
        """Write the CSV atomically (temporary file and rename)."""
        return atomic_write_text(path, self.to_csv())

    @classmethod
    def read_csv(cls, path: str | Path) -> JointLog:
        """Read a log written by :meth:`write_csv`."""
        lines = Path(path).read_text(encoding="utf-8").splitlines()
        header = lines[0].split(",")
        if len(header) < 3 or header[0] != "t" or header[-1] not in ("gripper", "vacuum"):
            raise ValueError(f"{path}: expected a header t,<joints...>,gripper (or vacuum), got {lines[0]!r}")
        out = cls(header[1:-1], header[-1])
        for line in lines[1:]:
            vals = [float(v) for v in line.split(",")]
            out.append(vals[0], np.array(vals[1:-1]), vals[-1])
        return out
