"""What the page shows for one frame and one configuration: masks, counts, detections, rejected blobs.

The detections are :func:`wsort.vision.detect`'s own. The masks are the detector's (the same threshold and
morphology functions, so the pixel count is what detection starts from). The detector of this version
does not say why it left a blob out, so each colour blob's top face (the detector's rule: V at least
``top_face_fraction`` of the blob's bright level) is matched against the detections, and for a top face
holding none the first failed test is recomputed here from the configuration's :class:`CubeShape` and
the detector's published constants, in the detector's order: area, number of touching cubes, sides,
aspect ratio, solidity. A blob that passes all of them and is still not detected is said to be so.
"""

from __future__ import annotations

import colorsys
import math
from dataclasses import dataclass

import numpy as np

from wsort.vision import Detection, VisionConfig, detect, vision_problem
from wsort.vision.detect import BRIGHT_PERCENTILE, MAX_TOUCHING_CUBES, MIN_COMPONENT_FRACTION, SIDE_TOLERANCE
from wsort.vision.masks import clean_mask, clip_roi, color_mask, to_hsv
from wsort.vision.thresholds import ColorRange, CubeShape

__all__ = ["Analysis", "Blob", "ColorCount", "analyze", "display_rgb", "overlay_rgba"]

OVERLAY_ALPHA = 170  # opacity of a mask pixel in the overlay, 0-255
SHADE_ALPHA = 130  # opacity of the black over the ROI's pixels that no shown mask holds, 0-255
MAX_BLOBS = 60  # blobs reported per colour (a wide range over a textured table makes thousands of specks)
POLYGON_EPSILON_PX = 1.0  # tolerance of the outline sent to the page [px]


@dataclass(frozen=True)
class Blob:
    """A top face of one colour's mask, as the page draws it.

    Attributes:
        color: Colour name.
        bbox: (x, y, width, height) [px], full image.
        outline: Simplified outer contour, ((u, v), ...) [px], full image.
        area_px: Top-face pixels [px].
        cubes: Detections whose centre lies on this top face.
        reason: Why it holds no cube (``None`` when it holds one or more).
    """

    color: str
    bbox: tuple[int, int, int, int]
    outline: tuple[tuple[int, int], ...]
    area_px: int
    cubes: int
    reason: str | None


@dataclass(frozen=True)
class ColorCount:
    """One colour's figures.

    Attributes:
        name: Colour name.
        pixels: Mask pixels in the ROI after the morphology [px].
        cubes: Cubes detected.
        specks: Mask components too small to be looked at (below the detector's speck size).
    """

    name: str
    pixels: int
    cubes: int
    specks: int


@dataclass(frozen=True)
class Analysis:
    """Everything the page draws for one frame and configuration.

    Attributes:
        roi: The ROI used (x, y, w, h) [px], clipped to the image.
        counts: One per colour, in configuration order.
        detections: The detector's cubes.
        blobs: Every colour's top faces, accepted and rejected (at most :data:`MAX_BLOBS` per colour).
        problem: What saving this configuration would refuse (the same line), or ``None``.
        masks: Colour name -> mask (bool, shape (H, W) of the full image).
    """

    roi: tuple[int, int, int, int]
    counts: tuple[ColorCount, ...]
    detections: tuple[Detection, ...]
    blobs: tuple[Blob, ...]
    problem: tuple[str, str] | None
    masks: dict[str, np.ndarray]


def display_rgb(rng: ColorRange) -> tuple[int, int, int]:
    """A saturated RGB colour at the middle of a hue range, to paint its mask with."""
    mid = (rng.hmin_deg + rng.width_deg / 2) % 360.0
    r, g, b = colorsys.hsv_to_rgb(mid / 360.0, 0.85, 1.0)
    return int(r * 255), int(g * 255), int(b * 255)


def _shape_reason(points: np.ndarray, shape: CubeShape) -> str | None:
    """The detector's shape tests on a pixel set (u, v), shape (N, 2): the first that fails, or ``None``."""
    import cv2

    hull = cv2.convexHull(points.astype(np.float32))
    (_, _), (rw, rh), _ = cv2.minAreaRect(hull)
    w, h = rw + 1.0, rh + 1.0  # pixel centres span one pixel less than the face
    side = math.sqrt(shape.area_px)
    lo, hi = SIDE_TOLERANCE[0] * side, SIDE_TOLERANCE[1] * side
    if not all(lo <= s <= hi for s in (w, h)):
        return f"sides {w:.0f} x {h:.0f} px, a cube's are {lo:.0f}-{hi:.0f} px"
    aspect = max(w, h) / min(w, h)
    if aspect > shape.max_aspect:
        return f"aspect ratio {aspect:.2f} above {shape.max_aspect:g}"
    solidity = len(points) / (cv2.contourArea(hull) + cv2.arcLength(hull, True) / 2 + 1.0)
    if solidity < shape.min_solidity:
        return f"solidity {solidity:.2f} below {shape.min_solidity:g} (not a filled square)"
    return None


def _reason(points: np.ndarray, shape: CubeShape, found: int) -> str:
    """Why a top face of ``len(points)`` pixels holds ``found`` cubes (the detector's tests, in its order)."""
    lo, hi = shape.area_ratio
    n = len(points)
    ratio = n / shape.area_px
    if ratio < lo:
        return f"area {n} px below {lo:g} x the cube's {shape.area_px:.0f} px"
    k = max(1, int(round(ratio)))
    if k == 1 and ratio > hi:
        return f"area {n} px is {ratio:.2f} cubes: above {hi:g} x one cube, too little for two"
    if k > MAX_TOUCHING_CUBES:
        return f"area {n} px is {ratio:.1f} cubes: more than {MAX_TOUCHING_CUBES} touching (a pad, the table?)"
    if k > 1:
        return f"area of {k} touching cubes, {found} of them square enough after the split"
    shape_reason = _shape_reason(points, shape)
    if shape_reason is not None:
        return shape_reason
    return "passes every test recomputed here, yet not detected (this vision version gives no reason)"


def analyze(image: np.ndarray, cfg: VisionConfig) -> Analysis:
    """Masks, counts, detections and top faces of every colour of ``cfg`` in an RGB image (H, W, 3).

    Raises:
        InputError: The ROI is empty or outside the image.
    """
    import cv2

    x0, y0, w, h = clip_roi(cfg.roi, image.shape)
    roi_cfg = cfg.with_roi((x0, y0, w, h))
    detections = tuple(detect(image, roi_cfg)) if cfg.colors else ()
    hsv = to_hsv(np.ascontiguousarray(image[y0:y0 + h, x0:x0 + w]))
    value = hsv[..., 2]
    shape = cfg.cube
    min_component = MIN_COMPONENT_FRACTION * shape.area_px * shape.area_ratio[0]
    counts: list[ColorCount] = []
    blobs: list[Blob] = []
    masks: dict[str, np.ndarray] = {}
    for name, rng in cfg.colors.items():
        mask = clean_mask(color_mask(hsv, rng), cfg.open_px, cfg.close_px)
        full = np.zeros(image.shape[:2], bool)
        full[y0:y0 + h, x0:x0 + w] = mask > 0
        masks[name] = full
        mine = [d for d in detections if d.color == name]
        n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        specks, kept = 0, 0
        for i in range(1, n):
            if stats[i, cv2.CC_STAT_AREA] < min_component:
                specks += 1
                continue
            inside = labels == i
            vals = value[inside]
            bright = float(np.percentile(vals, BRIGHT_PERCENTILE))
            top = (inside & (value >= shape.top_face_fraction * bright)).astype(np.uint8)
            m, top_labels, top_stats, _ = cv2.connectedComponentsWithStats(top, connectivity=8)
            for t in range(1, m):
                if kept >= MAX_BLOBS:
                    break
                face = (top_labels == t).astype(np.uint8)
                rows, cols = np.nonzero(face)
                on = [d for d in mine if 0 <= round(d.v) - y0 < h and 0 <= round(d.u) - x0 < w
                      and face[round(d.v) - y0, round(d.u) - x0]]
                area = int(top_stats[t, cv2.CC_STAT_AREA])
                if not on and area < min_component:
                    specks += 1  # a dark corner of a blob, too small to be looked at
                    continue
                points = np.stack([cols + x0, rows + y0], axis=1).astype(np.float64)
                contours, _ = cv2.findContours(face, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
                poly = cv2.approxPolyDP(max(contours, key=cv2.contourArea), POLYGON_EPSILON_PX, True).reshape(-1, 2)
                bx, by, bw, bh = (int(top_stats[t, k]) for k in (cv2.CC_STAT_LEFT, cv2.CC_STAT_TOP,
                                                                  cv2.CC_STAT_WIDTH, cv2.CC_STAT_HEIGHT))
                k_expected = max(1, int(round(area / shape.area_px)))
                reason = None if len(on) >= k_expected or (on and k_expected == 1) else _reason(points, shape, len(on))
                blobs.append(Blob(name, (bx + x0, by + y0, bw, bh),
                                  tuple((int(u) + x0, int(v) + y0) for u, v in poly), area, len(on), reason))
                kept += 1
        counts.append(ColorCount(name, int(np.count_nonzero(mask)), len(mine), specks))
    return Analysis((x0, y0, w, h), tuple(counts), detections, tuple(blobs), vision_problem(cfg), masks)


def overlay_rgba(shape: tuple[int, ...], roi: tuple[int, int, int, int], cfg: VisionConfig,
                 masks: dict[str, np.ndarray], shown: set[str] | None = None) -> np.ndarray:
    """The masks painted in their colours, the rest of the ROI shaded: RGBA uint8 of shape (H, W, 4).

    Args:
        shape: Image shape (H, W, ...).
        roi: The ROI used (x, y, w, h) [px], clipped to the image.
        cfg: The configuration (colour order: a later colour paints over an earlier one).
        masks: Colour name -> full-image bool mask, from :func:`analyze`.
        shown: Colours to paint (default all).
    """
    out = np.zeros((int(shape[0]), int(shape[1]), 4), np.uint8)
    x, y, w, h = roi
    out[y:y + h, x:x + w] = (0, 0, 0, SHADE_ALPHA)  # what no shown mask holds is shaded, so the masks stand out
    for name, rng in cfg.colors.items():
        if (shown is not None and name not in shown) or name not in masks:
            continue
        out[masks[name]] = (*display_rgb(rng), OVERLAY_ALPHA)
    return out
