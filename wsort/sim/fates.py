"""What happened to each cube: physics' verdict joined with the loop's own account and the faults injected.

Scoring only (it reads ground truth). Each cube of the run gets one :class:`CubeFate`:

* ``sorted`` — it rests on the pad of its colour (physics);
* ``misplaced`` — it rests on another colour's pad;
* ``skipped`` — the loop gave it up and said why (outside the recognition area, no pad for its colour,
  unreachable, grasp failed N times);
* ``missing`` — it vanished from the table (the ``missing`` fault);
* ``stopped`` — the run ended early (the cell stopped or stopped answering) before it was sorted;
* ``not_seen`` — the loop never detected it where it was (e.g. a cube of a sequential scenario that never
  appeared);
* ``lost`` — anything else: it was handled but did not end on its pad (e.g. dropped outside the view).

A loop record (a pick, a skip, a loss, a deferral) belongs to a cube when it has the cube's colour and lies
within :data:`MATCH_RADIUS` of a place the cube has been at: its start, where a fault or a singulation push
left it. Pushes are matched by scoring when they are made (the cube pushed is known from physics).

Besides the fate, :attr:`CubeFate.summary` tells the cube's story in a few words: ``sorted``, ``deferred 2
times then sorted``, ``pushed then sorted``, ``skipped: <reason>``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

MATCH_RADIUS = 0.02  # [m] a loop record this close to a place the cube has been (same colour) is about it
DEFER_MATCH_RADIUS = 0.01  # [m] a deferral this close (same colour) is about the cube: less than half the least
# distance of two cube centres (an edge), so two touching cubes of one colour are told apart
MATCH_PIXELS = 8.0  # [px] a skipped detection this close to the cube's start in the capture image is about it


@dataclass(frozen=True)
class CubeFate:
    """One cube's fate.

    Attributes:
        fate: ``sorted``, ``misplaced``, ``skipped``, ``missing``, ``stopped``, ``not_seen`` or ``lost``.
        detail: What happened, in words (the skip reason, the faults and what the loop did about them).
        picks: Pick attempts the loop made at this cube.
        faults: The faults injected on this cube (names).
        deferrals: How often the loop put its pick behind the others (no path then).
        pushes: Singulation pushes that moved it.
    """

    fate: str
    detail: str
    picks: int
    faults: tuple[str, ...] = ()
    deferrals: int = 0
    pushes: int = 0

    @property
    def summary(self) -> str:
        """The cube's story: e.g. ``deferred 2 times then sorted``, ``pushed then sorted``, ``skipped: <why>``."""
        steps = []
        if self.deferrals:
            steps.append(f"deferred {self.deferrals} time{'s' if self.deferrals > 1 else ''}")
        if self.pushes:
            steps.append("pushed" if self.pushes == 1 else f"pushed {self.pushes} times")
        end = f"skipped: {self.detail.split('; ')[0]}" if self.fate == "skipped" and self.detail else self.fate
        return ", ".join(steps) + " then " + end if steps else end


def _near(xy: Sequence[float], places: Iterable[Sequence[float]], radius: float = MATCH_RADIUS) -> bool:
    return any(float(np.hypot(xy[0] - p[0], xy[1] - p[1])) <= radius for p in places)


def cube_fate(color: str, places: Sequence[Sequence[float]], pad: str | None, *, vanished: bool,
              picks: Sequence[tuple[str, tuple[float, float], bool, bool]],
              skips: Sequence[tuple[str, tuple[float, float], str, tuple[float, float]]],
              losses: Sequence[tuple[str, tuple[float, float], str]],
              faults: Sequence[tuple[str, str]], stopped: str | None,
              pixel: Sequence[float] | None = None, deferred: Sequence[tuple[str, tuple[float, float]]] = (),
              pushes: int = 0) -> CubeFate:
    """The fate of one cube.

    Args:
        color: Its colour.
        places: Where it has been (x, y) [m]: its start, then where faults left it.
        pad: The pad it rests on at the end (physics), or ``None``.
        vanished: The ``missing`` fault took it off the table.
        picks: The loop's picks: (colour, detected xy, held, placed).
        skips: The loop's skips: (colour, detected xy, reason, detected pixel).
        losses: What the loop noticed going wrong: (colour, xy, what).
        faults: (name, detail) of the faults injected on this cube.
        stopped: Why the run stopped early, or ``None``.
        pixel: Where the capture pose's camera saw the cube's top face at the start [px] (a skip detected
            within :data:`MATCH_PIXELS` of it is about this cube, whatever table position a bad calibration gave).
        deferred: The loop's deferrals: (colour, detected xy).
        pushes: Singulation pushes that moved this cube (its places include where each left it).
    """
    mine = [p for p in picks if p[0] == color and _near(p[1], places)]
    my_skips = [s for s in skips if s[0] == color and (_near(s[1], places) or (
        pixel is not None and float(np.hypot(s[3][0] - pixel[0], s[3][1] - pixel[1])) <= MATCH_PIXELS))]
    noticed = sorted({w for c, xy, w in losses if c == color and _near(xy, places)})
    n_deferred = sum(1 for c, xy in deferred if c == color and _near(xy, places, DEFER_MATCH_RADIUS))
    names = tuple(n for n, _ in faults)
    parts = [d for _, d in faults]
    if noticed:
        parts.append("the loop noticed: " + "; ".join(noticed))
    if len(mine) > 1:
        parts.append(f"{len(mine)} pick attempts")
    if pad == color:
        fate = "sorted"
        if faults:
            parts.append("recovered and sorted")
    elif vanished:
        fate = "missing"
    elif pad is not None:
        fate = "misplaced"
        parts.append(f"rests on the {pad} pad")
    elif my_skips:
        fate = "skipped"
        parts.insert(0, my_skips[-1][2])
    elif stopped is not None:
        fate = "stopped"
        parts.append(f"the run stopped: {stopped}")
    elif not mine and not noticed:
        fate = "not_seen"
    else:
        fate = "lost"
    return CubeFate(fate, "; ".join(parts), len(mine), names, n_deferred, pushes)


__all__ = ["MATCH_PIXELS", "MATCH_RADIUS", "CubeFate", "cube_fate"]
