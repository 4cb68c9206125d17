"""What a cell reports back to the loop: the outcome of executing a trajectory, and one control step."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ExecutionResult:
    """What tracking one trajectory in physics did.

    Attributes:
        duration_s: Simulated time the move took [s] (whole steps; >= the trajectory's duration).
        steps: Physics steps taken.
        start_time_s: World time at the start [s].
        max_tracking_error_rad: Max over steps and joints of |measured q - q(t)| [rad].
        max_tracking_error_per_joint_rad: The same per arm joint [rad], shape (n,).
        final_error_rad: Max over joints of |measured q - final q| after the last step [rad].
        max_velocity_rad_s: Max over steps of the measured |qd| per joint [rad/s] (first differences of q).
    """

    duration_s: float
    steps: int
    start_time_s: float
    max_tracking_error_rad: float
    max_tracking_error_per_joint_rad: tuple[float, ...]
    final_error_rad: float
    max_velocity_rad_s: tuple[float, ...]


@dataclass(frozen=True)
class StepEvent:
    """One physics step, as reported to a step callback.

    Attributes:
        step: Steps taken by this robot so far (1 after the first).
        time_s: World time after the step [s].
        q: Measured arm joint positions [rad], shape (n,).
        gripper_m: Commanded pad-to-pad opening [m].
        phase: ``"move"``, ``"close"``, ``"open"`` or ``"hold"``.
    """

    step: int
    time_s: float
    q: np.ndarray
    gripper_m: float
    phase: str


StepCallback = Callable[[StepEvent], None]


@dataclass(frozen=True)
class ToolReading:
    """The tool's own sensor, as a real cell could read it.

    Attributes:
        gap_m: Measured pad-to-pad finger opening [m] (``None`` for a suction cup).
        sealed: The vacuum sensor sees a seal (``None`` for a gripper).
        holds: Whether the tool holds an object, judged from this reading alone.
    """

    gap_m: float | None
    sealed: bool | None
    holds: bool
