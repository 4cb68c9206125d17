"""Whether a vision configuration contradicts itself, as one (key, problem) pair: the browser tuner shows it
live, and :func:`wsort.vision.save_vision` refuses the same file with the same line.

The checks are :mod:`wsort.vision.thresholds`' (an empty or out-of-range colour range, two colours whose HSV
boxes share a pixel value): one place decides, whichever front end asks.
"""

from __future__ import annotations

from wsort.vision.thresholds import VisionConfig, check_color_range, check_overlaps, overlap_problem

__all__ = ["vision_problem"]


def vision_problem(cfg: VisionConfig) -> tuple[str, str] | None:
    """The first contradiction in a configuration as (dotted key, problem), or ``None``.

    Colours are checked in file order; an overlap is reported at the later of the two colours.
    """
    for name, rng in cfg.colors.items():
        problem = check_color_range(rng)
        if problem is not None:
            return f"colors.{name}", problem
    pair = check_overlaps(cfg.colors)
    if pair is not None:
        return f"colors.{pair[1]}", overlap_problem(*pair)
    return None
