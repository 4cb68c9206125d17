"""The tool's stops: close or open it, and check that an opening let go of the object.

A tool can fail to let go: in PyBullet a cube turned in the grasp once jammed both fingers at 21.6 of 40 mm
(stop-and-go, random 91, at 7016367), and the arm carried it off the pad. So every opening is checked by the
tool's own sensor (:meth:`TwoFingerGripper.let_go`, :meth:`SuctionCup.let_go`); a tool that did not let go is
closed and opened again, at most :data:`RELEASE_RETRIES` times, then the run stops (:class:`CellStopped`)
rather than move on with the object.
"""

from __future__ import annotations

from collections.abc import Callable

from wsort.cell.interface import CellInterface, CellStopped
from wsort.cell.results import ToolReading
from wsort.sort.outcome import SortOutcome
from wsort.tools import SuctionCup, TwoFingerGripper

RELEASE_RETRIES = 2  # times a tool that did not let go is closed and opened again before the run stops (random 91:
# closed and opened again once, the fingers opened and the cube stayed)


def tool_stop(iface: CellInterface, tool: TwoFingerGripper | SuctionCup, outcome: SortOutcome, close: bool,
              event: Callable[[str], None]) -> None:
    """Close or open the tool, a stop (and a stop for each retry), recorded in ``outcome``; ``event`` tells a
    retry.

    Raises:
        CellStopped: The tool still did not let go after :data:`RELEASE_RETRIES` more tries.
    """
    def actuate(closing: bool) -> ToolReading:
        outcome.stops.append(iface.arm_q())
        outcome.actuations += 1
        return iface.grip() if closing else iface.release()

    reading = actuate(close)
    if close:
        return
    for attempt in range(RELEASE_RETRIES + 1):
        if tool.let_go(reading.gap_m, reading.sealed):
            return
        what = ("the vacuum still seals" if reading.gap_m is None
                else f"the fingers stopped at {reading.gap_m * 1e3:.1f} mm")
        if attempt == RELEASE_RETRIES:
            raise CellStopped(f"the tool did not let go ({what}) after {RELEASE_RETRIES} more tries")
        event(f"the tool did not let go ({what}); closing and opening it again")
        outcome.release_retries += 1
        actuate(True)
        reading = actuate(False)


__all__ = ["RELEASE_RETRIES", "tool_stop"]
