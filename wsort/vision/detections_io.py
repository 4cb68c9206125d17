"""The detections file (``detections.yaml``, version 1): one entry per object found in an image.

Layout::

    version: 1
    image: capture.png              # what was looked at
    vision: calib/vision.yaml       # the thresholds used
    calibration: null               # the pixel-to-table calibration, if any
    roi: [81, 66, 478, 348]         # px, x, y, width, height
    detections:
      - {color: red, u: 165.02, v: 161.48, area_px: 1024.0, yaw_deg: 0.0, table_xy: [0.27, 0.1],
         shape: cube, size_px: 32.0, size_m: 0.0201, height_m: 0.02}
      - {color: red, u: 402.1, v: 190.7, area_px: 7950.0, yaw_deg: 0.0, table_xy: [0.25, -0.08],
         shape: ball, size_px: 50.3, size_m: 0.0599, height_m: 0.06}

``u, v`` are the top-face (cube) or disc (ball, cylinder) centre [px], ``yaw_deg`` the cube's yaw in the table
frame modulo 90 [deg] (0 for round objects), ``table_xy`` the table position [m] (``null`` without a
calibration). ``shape`` is ``cube``, ``ball`` or ``cylinder``; ``size_px`` the apparent size [px] (a cube's
top-face edge, a disc's radius by ray casting); ``size_m`` the edge or diameter [m] through the calibration as
if resting on the table, ``height_m`` the top's height [m] from the apparent size and the cell's kind of that
shape (both ``null`` without a calibration). Files without the last four keys read as cubes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from wsort.config import Node, write_yaml
from wsort.vision.detect import Detection

DETECTIONS_VERSION = 1


def detection_to_dict(d: Detection) -> dict[str, Any]:
    """One detection as plain YAML/JSON values (pixels to 3 decimals, metres to 5, degrees to 2)."""
    return {"color": d.color, "u": round(d.u, 3), "v": round(d.v, 3), "area_px": round(d.area_px, 1),
            "yaw_deg": round(d.yaw_deg, 2) % 90.0,  # in [0, 90) also where 89.996 rounds up
            "table_xy": None if d.table_xy is None else [round(d.table_xy[0], 5), round(d.table_xy[1], 5)],
            "shape": d.shape, "size_px": round(d.size_px, 2),
            "size_m": None if d.size_m is None else round(d.size_m, 5),
            "height_m": None if d.height_m is None else round(d.height_m, 5)}


def detections_to_dict(detections: Sequence[Detection], *, image: str | None = None, vision: str | None = None,
                       calibration: str | None = None, roi: Sequence[int] | None = None) -> dict[str, Any]:
    """The file's layout (see the module docstring)."""
    return {"version": DETECTIONS_VERSION, "image": image, "vision": vision, "calibration": calibration,
            "roi": None if roi is None else [int(v) for v in roi],
            "detections": [detection_to_dict(d) for d in detections]}


def save_detections(path: str | Path, detections: Sequence[Detection], **meta: Any) -> Path:
    """Write a detections file atomically; ``meta``: ``image``, ``vision``, ``calibration``, ``roi``."""
    return write_yaml(path, detections_to_dict(detections, **meta),
                      header="wsort detections: centre u, v [px], yaw_deg mod 90 (table frame), table_xy [m], shape, "
                             "size_px (cube edge, disc radius), size_m, height_m (top)")


def load_detections(path: str | Path) -> list[Detection]:
    """Read a detections file.

    Raises:
        ConfigError: The file is missing or invalid (names the file and key).
    """
    n = Node.load(path)
    n.version(DETECTIONS_VERSION)
    out = []
    for d in n.nodes("detections"):
        xy = d.vec("table_xy", 2) if d.has("table_xy") and d.raw("table_xy") is not None else None
        size_m = d.float("size_m", lo=0) if d.has("size_m") and d.raw("size_m") is not None else None
        height_m = d.float("height_m") if d.has("height_m") and d.raw("height_m") is not None else None
        out.append(Detection(d.str("color"), d.float("u"), d.float("v"), d.float("area_px", lo=0),
                             d.float("yaw_deg", lo=0, hi=90), None if xy is None else (xy[0], xy[1]),
                             d.str("shape", "cube", choices=("cube", "ball", "cylinder")),
                             d.float("size_px", 0.0, lo=0), size_m, height_m))
    return out
