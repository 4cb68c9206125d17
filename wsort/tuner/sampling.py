"""A pixel's HSV, and a colour range started from it (a click on a cube in the page).

The range follows the automatic tuner's rules (:mod:`wsort.vision.autotune`), applied to a small window
around the clicked pixel instead of a hue cluster:

* hue: the window's circular mean, widened to its farthest pixel, then by ``margin_deg`` on each side, but
  never past half the gap to another colour's range, so the new colour cannot overlap an existing one;
* ``smin`` halfway between the ROI's background saturation (its 95th percentile: the ROI is mostly table)
  and the window's lowest saturation, so the table stays out;
* ``vmin`` a fifth of the ROI's median V (near-black pixels have a noisy hue); S and V up to 255.

Its name is the colour it re-tunes when the pixel's hue lies in an existing range, else the nearest
canonical hue (the cell's colours first) not yet taken.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wsort.errors import InputError
from wsort.vision import ColorRange, VisionConfig
from wsort.vision.hues import circ_diff
from wsort.vision.masks import DEG_PER_HUE_STEP, clip_roi, to_hsv

__all__ = ["PixelSample", "SampledColor", "read_pixel", "sample_color"]

WINDOW_RADIUS_PX = 2  # the window around the clicked pixel: (2r + 1)^2 pixels
BACKGROUND_S_PERCENTILE = 95.0  # as the automatic tuner's table saturation bound
VMIN_FRACTION_OF_BACKGROUND = 0.2  # vmin = this x the ROI's median V (as the automatic tuner)
UNSATURATED_MARGIN = 30  # a pixel within this of the table's saturation is not a colour (as SATURATION_MARGIN)
SMIN_FALLBACK_MARGIN = 40  # smin below the window's lowest S when the pixel is barely saturated


@dataclass(frozen=True)
class PixelSample:
    """One pixel as the detector sees it.

    Attributes:
        x, y: Pixel [px], full image.
        rgb: Its colour, 0-255 each.
        hue_deg: Hue [deg], 0-360 (OpenCV's 256 levels).
        s, v: Saturation and value, 0-255.
    """

    x: int
    y: int
    rgb: tuple[int, int, int]
    hue_deg: float
    s: int
    v: int


@dataclass(frozen=True)
class SampledColor:
    """A colour range started from a pixel.

    Attributes:
        name: The colour it sets (an existing one it re-tunes, or a new name).
        range: The range.
        replaces: Whether ``name`` was already in the configuration.
        warnings: Anything a person should know (a grey pixel, a hue already claimed).
    """

    name: str
    range: ColorRange
    replaces: bool
    warnings: tuple[str, ...]


def _check_xy(image: np.ndarray, x: int, y: int) -> None:
    h, w = image.shape[:2]
    if not (0 <= x < w and 0 <= y < h):
        raise InputError(f"pixel ({x}, {y}) is outside the {w}x{h} image")


def read_pixel(image: np.ndarray, x: int, y: int) -> PixelSample:
    """The RGB and HSV of pixel (x, y) of an RGB image, shape (H, W, 3).

    Raises:
        InputError: (x, y) is outside the image.
    """
    _check_xy(image, x, y)
    px = np.ascontiguousarray(image[y:y + 1, x:x + 1])
    hsv = to_hsv(px)[0, 0]
    r, g, b = (int(c) for c in px[0, 0])
    return PixelSample(x, y, (r, g, b), round(float(hsv[0]) * DEG_PER_HUE_STEP, 2), int(hsv[1]), int(hsv[2]))


def _gap_deg(hue: float, rng: ColorRange, upward: bool) -> float:
    """Angle from ``hue`` to the nearer edge of ``rng`` going up (or down) the hue circle [deg]."""
    return (rng.hmin_deg - hue) % 360.0 if upward else (hue - rng.hmax_deg) % 360.0


def _unique(name: str, taken: set[str]) -> str:
    if name not in taken:
        return name
    k = 2
    while f"{name}_{k}" in taken:
        k += 1
    return f"{name}_{k}"


def sample_color(image: np.ndarray, cfg: VisionConfig, x: int, y: int, canonical_hues: Mapping[str, float],
                 margin_deg: float = 12.0, name: str | None = None) -> SampledColor:
    """A colour range from the window around pixel (x, y); see the module docstring.

    Args:
        image: RGB image, shape (H, W, 3), uint8.
        cfg: The configuration being tuned (its ROI, and the other colours to keep clear of).
        x, y: The clicked pixel [px].
        canonical_hues: Name -> hue [deg] to name a new colour.
        margin_deg: Widening of the window's hue span on each side [deg].
        name: The colour to set; default: see the module docstring.

    Raises:
        InputError: (x, y) is outside the image.
    """
    _check_xy(image, x, y)
    H, W = image.shape[:2]
    r = WINDOW_RADIUS_PX
    win = to_hsv(np.ascontiguousarray(image[max(y - r, 0):min(y + r + 1, H), max(x - r, 0):min(x + r + 1, W)]))
    hues = win[..., 0].ravel().astype(float) * DEG_PER_HUE_STEP
    sats = win[..., 1].ravel()
    a = np.radians(hues)
    mean = math.degrees(math.atan2(float(np.sin(a).mean()), float(np.cos(a).mean()))) % 360.0
    spread = max(abs(circ_diff(float(h), mean)) for h in hues) + DEG_PER_HUE_STEP / 2

    rx, ry, rw, rh = clip_roi(cfg.roi, image.shape)
    roi_hsv = to_hsv(np.ascontiguousarray(image[ry:ry + rh, rx:rx + rw]))
    bg_s95 = float(np.percentile(roi_hsv[..., 1], BACKGROUND_S_PERCENTILE))
    bg_v = float(np.median(roi_hsv[..., 2]))
    warnings: list[str] = []
    s_lo = int(sats.min())
    if s_lo > bg_s95 + UNSATURATED_MARGIN:
        smin = int(math.ceil((bg_s95 + s_lo) / 2))
    else:
        smin = max(s_lo - SMIN_FALLBACK_MARGIN, 0)
        warnings.append(f"pixel ({x}, {y}) has saturation {s_lo}, close to the table's ({bg_s95:.0f}, 95th percentile "
                        f"of the ROI): the range may hold the table")
    vmin = int(round(VMIN_FRACTION_OF_BACKGROUND * bg_v))

    if name is None:
        owner = next((n for n, rng in cfg.colors.items() if rng.contains_hue(mean)), None)
        if owner is not None:
            name = owner
        else:
            nearest = min(canonical_hues, key=lambda n: abs(circ_diff(mean, canonical_hues[n])))
            name = _unique(nearest, set(cfg.colors))
    others = {n: rng for n, rng in cfg.colors.items() if n != name}
    lo_edge, hi_edge = (mean - spread) % 360.0, (mean + spread) % 360.0
    m_lo = m_hi = margin_deg
    for other_name, rng in others.items():
        if rng.contains_hue(mean):
            warnings.append(f"hue {mean:.1f} deg is inside {other_name}'s range {rng.hmin_deg:g}-{rng.hmax_deg:g} deg: "
                            f"narrow {other_name} first, or saving will refuse the overlap")
            continue
        m_hi = min(m_hi, _gap_deg(hi_edge, rng, upward=True) / 2)
        m_lo = min(m_lo, _gap_deg(lo_edge, rng, upward=False) / 2)
    hmin, hmax = round((lo_edge - max(m_lo, 0.0)) % 360.0, 2), round((hi_edge + max(m_hi, 0.0)) % 360.0, 2)
    return SampledColor(name, ColorRange(hmin, hmax, smin, 255, vmin, 255), name in cfg.colors, tuple(warnings))
