"""Candidate boxes packed side by side into one image, so that each colour's threshold, morphology and
labelling run once per frame instead of once per candidate.

Detection (:mod:`wsort.vision.detect`) finds its candidates as the outer contours of one loose S/V
threshold over the ROI; each is then searched for every colour inside its own box, padded by the
morphology's size, with everything outside its filled contour masked off. On a 640x480 frame those boxes
are a few thousand pixels each, and the work per box is a dozen OpenCV calls whose fixed cost (the call and
the thread pool's dispatch) outweighs the pixels. A :class:`Layer` holds one colour's cleaned mask over all
the boxes at once, laid side by side with a column of zeros between them.

The result is the same as box by box. A box holds its contour with ``pad`` pixels of zeros on every side
(``pad`` at least the morphology's kernel), so neither the opening nor the closing reaches from one box
into the next, and a component never spans two boxes. A box that the ROI's edge cuts off has no such margin
(OpenCV's morphology treats the outside of an image as neutral, not as zeros), and neither has a very large
one, whose height would pad every other box: each of those is a mosaic of its own, which is its box exactly.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.vision.masks import clean_mask, color_mask
from wsort.vision.thresholds import ColorRange

TILE_GAP_PX = 1  # zeros between two boxes of a mosaic [px], on top of their own padding
MAX_SHARED_BOX_AREAS = 64.0  # a box of more than this many cube areas is a mosaic of its own


@dataclass(frozen=True)
class Candidate:
    """One outer contour of the loose threshold and its padded box.

    Attributes:
        contour: Its points [px], ROI coordinates, as ``cv2.findContours`` gives them.
        x0, y0, x1, y1: The padded box [px], ROI coordinates, clipped to the ROI (``x1``, ``y1`` exclusive).
        clipped: Whether the ROI's edge cut the padding off on some side.
    """

    contour: np.ndarray
    x0: int
    y0: int
    x1: int
    y1: int
    clipped: bool


def candidate(contour: np.ndarray, box: Sequence[int], pad: int, roi_size: tuple[int, int]) -> Candidate:
    """The :class:`Candidate` of a contour with bounding box ``box`` (x, y, w, h) [px], padded by ``pad`` and
    clipped to an ROI of ``roi_size`` (w, h) [px]."""
    bx, by, bw, bh = box
    x0, y0 = bx - pad, by - pad
    x1, y1 = bx + bw + pad, by + bh + pad
    w, h = roi_size
    clipped = x0 < 0 or y0 < 0 or x1 > w or y1 > h
    return Candidate(contour, max(x0, 0), max(y0, 0), min(x1, w), min(y1, h), clipped)


@dataclass(frozen=True)
class Layer:
    """One colour's cleaned mask over a mosaic of candidate boxes.

    Attributes:
        color_index: The colour's index in the configuration's order.
        mask: Its pixels after the morphology, 0/255 uint8, shape (H, W) of the mosaic.
        value: The V channel over the same mosaic (a view).
        tile_x: The first mosaic column of each box, ascending.
        origins: The ROI position (x, y) [px] of each box's first pixel.
    """

    color_index: int
    mask: np.ndarray
    value: np.ndarray
    tile_x: tuple[int, ...]
    origins: tuple[tuple[int, int], ...]

    def to_roi(self, x: int) -> tuple[int, int]:
        """The shift (dx, dy) [px] from mosaic to ROI coordinates for anything in the box holding column ``x``."""
        i = bisect.bisect_right(self.tile_x, x) - 1
        ox, oy = self.origins[i]
        return ox - self.tile_x[i], oy


def groups(candidates: Sequence[Candidate], cube_area_px: float) -> list[list[Candidate]]:
    """The candidates in mosaics: one shared by every box with its full padding and of at most
    :data:`MAX_SHARED_BOX_AREAS` cube areas, one each for the others (in the given order)."""
    limit = MAX_SHARED_BOX_AREAS * cube_area_px
    shared = [c for c in candidates if not c.clipped and (c.x1 - c.x0) * (c.y1 - c.y0) <= limit]
    alone = [[c] for c in candidates if c.clipped or (c.x1 - c.x0) * (c.y1 - c.y0) > limit]
    return ([shared] if shared else []) + alone


def layers(hsv: np.ndarray, group: Sequence[Candidate], colors: Sequence[ColorRange], luts: Sequence[np.ndarray],
           open_px: int, close_px: int, min_pixels: float) -> Iterator[Layer]:
    """Each colour's :class:`Layer` over a mosaic of ``group``, the HSV image of the ROI ``hsv``; a colour with
    fewer than ``min_pixels`` of its pixels in every box (before the morphology) yields none, and a box in
    which it has fewer is blanked before the morphology, as the box on its own would be skipped."""
    import cv2

    if len(group) == 1:
        c = group[0]
        tile_hsv = hsv[c.y0:c.y1, c.x0:c.x1]
        region = np.zeros(tile_hsv.shape[:2], np.uint8)
        cv2.drawContours(region, [c.contour], -1, 255, cv2.FILLED, offset=(-c.x0, -c.y0))
        tile_x: tuple[int, ...] = (0,)
    else:
        widths = [c.x1 - c.x0 for c in group]
        starts = np.concatenate(([0], np.cumsum(np.asarray(widths) + TILE_GAP_PX)[:-1])).tolist()
        height = max(c.y1 - c.y0 for c in group)
        tile_hsv = np.zeros((height, int(sum(widths)) + TILE_GAP_PX * (len(group) - 1), 3), np.uint8)
        region = np.zeros(tile_hsv.shape[:2], np.uint8)
        for c, x in zip(group, starts, strict=True):
            tile_hsv[:c.y1 - c.y0, x:x + c.x1 - c.x0] = hsv[c.y0:c.y1, c.x0:c.x1]
            cv2.drawContours(region, [c.contour], -1, 255, cv2.FILLED, offset=(x - c.x0, -c.y0))
        tile_x = tuple(starts)
    hue = np.ascontiguousarray(tile_hsv[..., 0])
    value = tile_hsv[..., 2]
    origins = tuple((c.x0, c.y0) for c in group)
    ends = [x + c.x1 - c.x0 for x, c in zip(tile_x, group, strict=True)]
    for ci, (rng, lut) in enumerate(zip(colors, luts, strict=True)):
        mask = cv2.bitwise_and(color_mask(tile_hsv, rng, lut, hue), region)
        kept = 0
        for x, end in zip(tile_x, ends, strict=True):
            if cv2.countNonZero(mask[:, x:end]) < min_pixels:
                mask[:, x:end] = 0
            else:
                kept += 1
        if kept:
            yield Layer(ci, clean_mask(mask, open_px, close_px), value, tile_x, origins)
