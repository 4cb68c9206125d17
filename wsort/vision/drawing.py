"""Small drawing helpers shared by the preview and the annotated image (OpenCV, RGB images)."""

from __future__ import annotations

import colorsys
from pathlib import Path

import numpy as np

from wsort.config import atomic_write_bytes
from wsort.errors import InputError
from wsort.vision.thresholds import ColorRange

FONT_SCALE = 0.5
LABEL_BAND_PX = 22


def range_rgb(rng: ColorRange) -> tuple[int, int, int]:
    """A light RGB colour at the middle of a hue range (to draw a colour's labels in)."""
    mid = (rng.hmin_deg + rng.width_deg / 2) % 360.0
    r, g, b = colorsys.hsv_to_rgb(mid / 360.0, 0.6, 1.0)
    return int(r * 255), int(g * 255), int(b * 255)


def put_label(img: np.ndarray, text: str, org: tuple[int, int], rgb: tuple[int, int, int]) -> None:
    """Text on a dark box, readable on any background (draws in place; ``org`` is the baseline start)."""
    import cv2

    (tw, th), base = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, FONT_SCALE, 1)
    x, y = org
    cv2.rectangle(img, (x - 2, y - th - 3), (x + tw + 2, y + base), (32, 32, 32), cv2.FILLED)
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, FONT_SCALE, rgb, 1, cv2.LINE_AA)


def with_band(tile: np.ndarray, text: str, rgb: tuple[int, int, int] = (255, 255, 255)) -> np.ndarray:
    """The tile with a dark label band on top."""
    band = np.full((LABEL_BAND_PX, tile.shape[1], 3), 32, np.uint8)
    put_label(band, text, (6, LABEL_BAND_PX - 7), rgb)
    return np.vstack([band, tile])


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    """Write an RGB image as PNG atomically.

    Raises:
        InputError: Not a .png path, or the folder cannot be written.
    """
    import cv2

    p = Path(path)
    if p.suffix.lower() != ".png":
        raise InputError(f"{p}: expected a .png path")
    ok, buf = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    if not ok:
        raise InputError(f"{p}: PNG encoding failed")
    return atomic_write_bytes(p, buf.tobytes())
