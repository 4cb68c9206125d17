"""Whether a vision configuration contradicts itself: an empty range, or two colours claiming one pixel.

Checked on every save (:func:`wsort.vision.save_vision`), so the command line and the browser tuner
refuse the same files with the same one-line message.

* **Empty**: a hue range with ``hmin_deg == hmax_deg`` (a wrapping range has ``hmin_deg > hmax_deg``), or
  one that holds none of the detector's hue levels (OpenCV's ``COLOR_RGB2HSV_FULL`` has 256 levels,
  1.41 deg apart); S or V with a low bound above the high one (:func:`check_color_range`).
* **Overlap**: two colours whose HSV boxes share a pixel value, i.e. their hue look-up tables share a level
  *and* their S intervals and their V intervals intersect. Such a pixel would be reported as both colours.
  Hue is compared on the levels the detector actually uses, so two ranges that meet between two levels
  (as auto-tuning's ranges may, at half the gap between clusters) do not overlap.
"""

from __future__ import annotations

import numpy as np

from wsort.vision.masks import DEG_PER_HUE_STEP, hue_lut
from wsort.vision.thresholds import ColorRange, VisionConfig, check_color_range

__all__ = ["color_problem", "overlap_problem", "vision_problem"]


def _hue_text(rng: ColorRange) -> str:
    return f"{rng.hmin_deg:g}-{rng.hmax_deg:g} deg"


def color_problem(rng: ColorRange) -> str | None:
    """The problem with one colour's range (out of bounds, or empty), or ``None`` when it is usable."""
    problem = check_color_range(rng)
    if problem is not None:
        return problem
    if rng.hmin_deg == rng.hmax_deg:
        return (f"hue range {_hue_text(rng)} is empty (hmin_deg = hmax_deg; a range through 0 has "
                f"hmin_deg > hmax_deg, e.g. 350 -> 10)")
    if not np.any(hue_lut(rng)):
        return (f"hue range {_hue_text(rng)} holds no hue level of the detector (levels are "
                f"{DEG_PER_HUE_STEP:.2f} deg apart)")
    return None


def overlap_problem(name_a: str, a: ColorRange, name_b: str, b: ColorRange) -> str | None:
    """How two colours' HSV boxes overlap (said of ``b``), or ``None`` when no pixel can be both."""
    shared = np.nonzero(hue_lut(a) & hue_lut(b))[0]
    if shared.size == 0:
        return None
    if max(a.smin, b.smin) > min(a.smax, b.smax) or max(a.vmin, b.vmin) > min(a.vmax, b.vmax):
        return None
    lo, hi = shared[0] * DEG_PER_HUE_STEP, shared[-1] * DEG_PER_HUE_STEP
    return (f"overlaps {name_a}: hue {_hue_text(b)} and {name_a}'s {_hue_text(a)} share {shared.size} hue "
            f"level(s) ({lo:.1f}-{hi:.1f} deg), and their S ({b.smin}-{b.smax}, {a.smin}-{a.smax}) and V "
            f"({b.vmin}-{b.vmax}, {a.vmin}-{a.vmax}) intersect: a pixel there would be both colours")


def vision_problem(cfg: VisionConfig) -> tuple[str, str] | None:
    """The first contradiction in a configuration as (dotted key, problem), or ``None``.

    Colours are checked in file order; an overlap is reported at the later of the two colours.
    """
    items = list(cfg.colors.items())
    for name, rng in items:
        problem = color_problem(rng)
        if problem is not None:
            return f"colors.{name}", problem
    for j, (name_b, b) in enumerate(items):
        for name_a, a in items[:j]:
            problem = overlap_problem(name_a, a, name_b, b)
            if problem is not None:
                return f"colors.{name_b}", problem
    return None
