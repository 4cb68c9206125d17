"""The threshold preview: the image and each colour's mask beside it, labelled, in one PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wsort.vision.drawing import range_rgb, with_band, write_png
from wsort.vision.masks import check_image, clean_mask, clip_roi, color_mask, to_hsv
from wsort.vision.thresholds import VisionConfig

PREVIEW_COLUMNS = 2
MASK_BACKGROUND = 24  # grey level of pixels outside a mask


def preview_image(image: np.ndarray, cfg: VisionConfig) -> np.ndarray:
    """The preview as an RGB array: tiles of the input (ROI drawn) and of every colour's mask.

    Each mask tile shows the pixels a colour's range keeps (after the morphology), in their own colours,
    over dark grey; outside the ROI is darker still. The label gives the range and the pixel count.
    """
    import cv2

    img = check_image(image)
    x, y, w, h = clip_roi(cfg.roi, img.shape)
    first = img.copy()
    cv2.rectangle(first, (x, y), (x + w - 1, y + h - 1), (255, 255, 0), 1)
    tiles = [with_band(first, f"input {img.shape[1]}x{img.shape[0]}, ROI x={x} y={y} {w}x{h}")]
    hsv = to_hsv(img[y:y + h, x:x + w])
    for name, rng in cfg.colors.items():
        mask = clean_mask(color_mask(hsv, rng), cfg.open_px, cfg.close_px) > 0
        tile = np.full_like(img, MASK_BACKGROUND // 2)
        roi_tile = np.full((h, w, 3), MASK_BACKGROUND, np.uint8)
        roi_tile[mask] = img[y:y + h, x:x + w][mask]
        tile[y:y + h, x:x + w] = roi_tile
        label = (f"{name}: H {rng.hmin_deg:g}-{rng.hmax_deg:g} deg, S {rng.smin}-{rng.smax}, "
                 f"V {rng.vmin}-{rng.vmax}: {int(mask.sum())} px")
        tiles.append(with_band(tile, label, range_rgb(rng)))
    while len(tiles) % PREVIEW_COLUMNS:
        tiles.append(np.zeros_like(tiles[0]))
    rows = [np.hstack(tiles[i:i + PREVIEW_COLUMNS]) for i in range(0, len(tiles), PREVIEW_COLUMNS)]
    return np.vstack(rows)


def write_preview(path: str | Path, image: np.ndarray, cfg: VisionConfig) -> Path:
    """Write :func:`preview_image` as a PNG (atomically)."""
    return write_png(path, preview_image(image, cfg))
