"""From an RGB image to per-colour binary masks: ROI crop, HSV conversion and thresholds with hue wrap.

Hue is computed with OpenCV's ``COLOR_RGB2HSV_FULL`` (0-255 for 0-360 deg, 1.41 deg a step, twice the
resolution of the 0-179 scale); ranges in degrees are turned into a 256-entry look-up table, which handles
a range wrapping through 0 at no cost.
"""

from __future__ import annotations

import functools

import numpy as np

from wsort.errors import InputError
from wsort.vision.thresholds import HUE_FULL_DEG, ColorRange

HUE_STEPS = 256  # hue levels of COLOR_RGB2HSV_FULL
DEG_PER_HUE_STEP = HUE_FULL_DEG / HUE_STEPS  # [deg]


def clip_roi(roi: tuple[int, int, int, int], shape: tuple[int, ...]) -> tuple[int, int, int, int]:
    """The part of ``roi`` (x, y, w, h) [px] inside an image of ``shape`` (H, W, ...).

    Raises:
        InputError: The ROI is empty or lies outside the image.
    """
    x, y, w, h = (int(v) for v in roi)
    H, W = int(shape[0]), int(shape[1])
    if w <= 0 or h <= 0:
        raise InputError(f"ROI x={x}, y={y}, width={w}, height={h} is empty (width and height must be > 0)")
    x0, y0, x1, y1 = max(x, 0), max(y, 0), min(x + w, W), min(y + h, H)
    if x1 <= x0 or y1 <= y0:
        raise InputError(f"ROI x={x}, y={y}, width={w}, height={h} does not overlap the {W}x{H} image")
    return x0, y0, x1 - x0, y1 - y0


def check_image(image: np.ndarray) -> np.ndarray:
    """Check an RGB image, shape (H, W, 3), and return it as contiguous uint8.

    Raises:
        InputError: Not an (H, W, 3) array.
    """
    img = np.asarray(image)
    if img.ndim != 3 or img.shape[2] != 3 or img.shape[0] < 1 or img.shape[1] < 1:
        raise InputError(f"expected an RGB image of shape (H, W, 3), got shape {img.shape}")
    if img.dtype != np.uint8:
        img = np.clip(img, 0, 255).astype(np.uint8)
    return np.ascontiguousarray(img)


def crop(image: np.ndarray, roi: tuple[int, int, int, int]) -> tuple[np.ndarray, tuple[int, int, int, int]]:
    """The ROI of an image (a view) and the ROI actually used, clipped to the image."""
    x, y, w, h = clip_roi(roi, image.shape)
    return image[y:y + h, x:x + w], (x, y, w, h)


def to_hsv(rgb: np.ndarray) -> np.ndarray:
    """HSV of an RGB uint8 image: H 0-255 over 360 deg, S and V 0-255; shape (H, W, 3) uint8."""
    import cv2

    # a crop of a contiguous image is read in place (OpenCV takes a row stride); anything else is copied first
    src = rgb if rgb.strides[1:] == (3, 1) else np.ascontiguousarray(rgb)
    return cv2.cvtColor(src, cv2.COLOR_RGB2HSV_FULL)


def hue_deg(hsv: np.ndarray) -> np.ndarray:
    """Hue [deg] of an HSV image from :func:`to_hsv` (any shape of the H channel)."""
    return hsv[..., 0].astype(np.float64) * DEG_PER_HUE_STEP


def hue_lut(rng: ColorRange) -> np.ndarray:
    """A 256-entry look-up table: 255 where the hue step's angle lies in the range, else 0."""
    steps = np.arange(HUE_STEPS) * DEG_PER_HUE_STEP
    if rng.wraps:
        inside = (steps >= rng.hmin_deg) | (steps <= rng.hmax_deg)
    else:
        inside = (steps >= rng.hmin_deg) & (steps <= rng.hmax_deg)
    return np.where(inside, 255, 0).astype(np.uint8)


def color_mask(hsv: np.ndarray, rng: ColorRange, lut: np.ndarray | None = None,
               hue: np.ndarray | None = None) -> np.ndarray:
    """Binary mask (0/255, uint8, shape (H, W)) of the pixels inside a colour's HSV box.

    Args:
        hsv: HSV image from :func:`to_hsv`, shape (H, W, 3).
        rng: The colour's range.
        lut: Its :func:`hue_lut`, when already built.
        hue: The contiguous H channel, when already split off (saves a copy per colour).
    """
    import cv2

    lut = hue_lut(rng) if lut is None else lut
    hue_ok = cv2.LUT(np.ascontiguousarray(hsv[..., 0]) if hue is None else hue, lut)
    sv_ok = cv2.inRange(hsv, (0, rng.smin, rng.vmin), (255, rng.smax, rng.vmax))
    return cv2.bitwise_and(hue_ok, sv_ok, dst=hue_ok)


def clean_mask(mask: np.ndarray, open_px: int, close_px: int) -> np.ndarray:
    """Morphological opening (drops specks) then closing (fills pinholes) with square kernels [px]."""
    import cv2

    out = mask
    if open_px > 1:
        out = cv2.morphologyEx(out, cv2.MORPH_OPEN, _square_kernel(open_px))
    if close_px > 1:
        out = cv2.morphologyEx(out, cv2.MORPH_CLOSE, _square_kernel(close_px))
    return out


@functools.lru_cache(maxsize=16)
def _square_kernel(size_px: int) -> np.ndarray:
    kernel = np.ones((size_px, size_px), np.uint8)
    kernel.setflags(write=False)
    return kernel
