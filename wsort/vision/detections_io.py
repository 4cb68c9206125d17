"""The detections file (``detections.yaml``, version 1): one entry per cube found in an image.

Layout::

    version: 1
    image: capture.png              # what was looked at
    vision: calib/vision.yaml       # the thresholds used
    calibration: null               # the pixel-to-table calibration, if any
    roi: [81, 66, 478, 348]         # px, x, y, width, height
    detections:
      - {color: red, u: 165.02, v: 161.48, area_px: 1024.0, yaw_deg: 0.0, table_xy: [0.27, 0.1]}

``u, v`` are the top-face centre [px], ``yaw_deg`` the cube's yaw in the table frame modulo 90 [deg],
``table_xy`` the table position [m] (``null`` without a calibration).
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
            "table_xy": None if d.table_xy is None else [round(d.table_xy[0], 5), round(d.table_xy[1], 5)]}


def detections_to_dict(detections: Sequence[Detection], *, image: str | None = None, vision: str | None = None,
                       calibration: str | None = None, roi: Sequence[int] | None = None) -> dict[str, Any]:
    """The file's layout (see the module docstring)."""
    return {"version": DETECTIONS_VERSION, "image": image, "vision": vision, "calibration": calibration,
            "roi": None if roi is None else [int(v) for v in roi],
            "detections": [detection_to_dict(d) for d in detections]}


def save_detections(path: str | Path, detections: Sequence[Detection], **meta: Any) -> Path:
    """Write a detections file atomically; ``meta``: ``image``, ``vision``, ``calibration``, ``roi``."""
    return write_yaml(path, detections_to_dict(detections, **meta),
                      header="wsort detections: top-face centre u, v [px], yaw_deg mod 90 (table frame), table_xy [m]")


def load_detections(path: str | Path) -> list[Detection]:
    """Read a detections file.

    Raises:
        ConfigError: The file is missing or invalid (names the file and key).
    """
    n = Node.load(path)
    n.version(DETECTIONS_VERSION)
    out = []
    for d in n.nodes("detections"):
        xy = d.vec("table_xy", 2) if d.has("table_xy") else None
        out.append(Detection(d.str("color"), d.float("u"), d.float("v"), d.float("area_px", lo=0),
                             d.float("yaw_deg", lo=0, hi=90), None if xy is None else (xy[0], xy[1])))
    return out
