"""The annotated detection image: the ROI, and each detection's box, centre and label."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from wsort.vision.detect import IMAGE_TO_TABLE_AXES, Detection
from wsort.vision.drawing import put_label, range_rgb, write_png
from wsort.vision.masks import check_image, clip_roi
from wsort.vision.thresholds import VisionConfig

CENTRE_MARK_PX = 5


def _image_angle(yaw_deg: float) -> float:
    """Image edge angle [rad] of a table yaw, under the capture pose's axes (the box is drawn with it)."""
    t = math.radians(yaw_deg)
    du, dv = np.linalg.solve(IMAGE_TO_TABLE_AXES, np.array([math.cos(t), math.sin(t)]))
    return math.atan2(float(dv), float(du))


def annotate_image(image: np.ndarray, detections: Sequence[Detection], cfg: VisionConfig) -> np.ndarray:
    """A copy of the image with the ROI, and per detection its square box, centre cross and a label
    (colour, yaw, table position when known)."""
    import cv2

    out = check_image(image).copy()
    x, y, w, h = clip_roi(cfg.roi, out.shape)
    cv2.rectangle(out, (x, y), (x + w - 1, y + h - 1), (255, 255, 0), 1)
    for i, d in enumerate(detections):
        rgb = range_rgb(cfg.colors[d.color]) if d.color in cfg.colors else (255, 255, 255)
        side = math.sqrt(max(d.area_px, 1.0))
        box = cv2.boxPoints(((d.u, d.v), (side, side), math.degrees(_image_angle(d.yaw_deg))))
        cv2.polylines(out, [np.round(box).astype(np.int32)], True, (255, 255, 255), 1, cv2.LINE_AA)
        cu, cv_ = int(round(d.u)), int(round(d.v))
        cv2.line(out, (cu - CENTRE_MARK_PX, cv_), (cu + CENTRE_MARK_PX, cv_), (0, 0, 0), 1)
        cv2.line(out, (cu, cv_ - CENTRE_MARK_PX), (cu, cv_ + CENTRE_MARK_PX), (0, 0, 0), 1)
        text = f"{i + 1} {d.color} {d.yaw_deg:.1f}deg"
        if d.table_xy is not None:
            text += f" ({d.table_xy[0]:.3f}, {d.table_xy[1]:.3f}) m"
        put_label(out, text, (int(d.u - side / 2), int(d.v - side / 2 - 6)), rgb)
    return out


def write_annotated(path: str | Path, image: np.ndarray, detections: Sequence[Detection], cfg: VisionConfig) -> Path:
    """Write :func:`annotate_image` as a PNG (atomically)."""
    return write_png(path, annotate_image(image, detections, cfg))
