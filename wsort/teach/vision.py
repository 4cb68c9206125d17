"""The scene camera's view for the learner: the detection configuration at its scale, the hand, the containers.

Detection is the wrist camera's (:func:`wsort.vision.detect`, the same HSV ranges and face checks); only the
expected top-face area changes, computed from the scene camera's calibrated pose and intrinsics, and the
region of interest is the whole image.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from wsort.calibration.scene import SceneCalibration
from wsort.config import Box2D, Cell
from wsort.vision import Detection, VisionConfig, detect

SCENE_AREA_RATIO = (0.45, 1.9)  # accepted blob area / expected: the expected area varies with depth over the table
HAND_HSV_LOW = (5, 45, 110)  # OpenCV HSV (H 0-180): a skin tone, hue 10-40 deg, pale (below every colour's S floor)
HAND_HSV_HIGH = (20, 118, 255)
HAND_NEAR_PX = 30.0  # [px] an object this close to hand pixels is in the hand's reach
CONTAINER_FILL_DIFF = 14  # grey levels per channel: a container's top is one flat colour
MAX_CONTAINER_SHARE = 0.2  # of the image: a larger region from the drop point is the table, not a container
MIN_CONTAINER_PX = 40
SAME_FACE_PX = 4.0  # [px] two faces of one colour this close (|du| + |dv|) are one


def project(cal: SceneCalibration, points: np.ndarray) -> np.ndarray:
    """Pixels (u, v), shape (N, 2), of cell points (N, 3) [m] through the calibrated scene camera."""
    import cv2

    T_cell_to_camera = np.linalg.inv(cal.T_camera_to_cell)
    rvec, _ = cv2.Rodrigues(T_cell_to_camera[:3, :3])
    dist = np.array([cal.dist[0], cal.dist[1], 0.0, 0.0, 0.0])
    uv, _ = cv2.projectPoints(np.asarray(points, dtype=np.float64).reshape(-1, 3), rvec, T_cell_to_camera[:3, 3], cal.K,
                              dist)
    return uv.reshape(-1, 2)


def face_area_px(cal: SceneCalibration, x: float, y: float, edge: float) -> float:
    """The area [px] of a cube's top face at (x, y) [m] as the scene camera sees it."""
    import cv2

    e = edge
    square = np.array([[x - e / 2, y - e / 2, e], [x + e / 2, y - e / 2, e], [x + e / 2, y + e / 2, e],
                       [x - e / 2, y + e / 2, e]])
    return float(cv2.contourArea(project(cal, square).astype(np.float32)))


def scene_visions(vision: VisionConfig, cal: SceneCalibration, cell: Cell) -> tuple[VisionConfig, ...]:
    """``vision`` for the scene camera: the whole image, at two scales. A face's sides must lie within 0.8-1.25
    of the expected edge, and across the table the camera sees a cube's face from about 100 px (far) to 260 px
    (near): one configuration for the near half of the areas, one for the far half (:func:`detect_scene`)."""
    t = cell.table
    areas = [face_area_px(cal, x, y, cell.cube.edge) for x in t.x for y in t.y]
    lo, hi = min(areas), max(areas)
    mid = float(np.sqrt(lo * hi))
    out = []
    for a in (float(np.sqrt(lo * mid)), float(np.sqrt(mid * hi))):
        cube = dataclasses.replace(vision.cube, area_px=a, area_ratio=SCENE_AREA_RATIO)
        out.append(dataclasses.replace(vision, roi=(0, 0, cal.size[0], cal.size[1]), cube=cube))
    return tuple(out)


def detect_scene(image: np.ndarray, visions: tuple[VisionConfig, ...], to_table: Any) -> list[Detection]:
    """The shared detection at each of ``visions``' scales; a face found at two scales is kept once."""
    out: list[Detection] = []
    for cfg in visions:
        for d in detect(image, cfg, to_table=to_table):
            if not any(o.color == d.color and abs(o.u - d.u) + abs(o.v - d.v) < SAME_FACE_PX for o in out):
                out.append(d)
    return out


def hand_distance(image: np.ndarray) -> np.ndarray:
    """Per pixel, the distance [px] to the nearest hand pixel (large everywhere when no hand is seen)."""
    import cv2

    hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
    hand = cv2.inRange(hsv, np.array(HAND_HSV_LOW), np.array(HAND_HSV_HIGH))
    hand = cv2.morphologyEx(hand, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    if not hand.any():
        return np.full(hand.shape, 1e6, dtype=np.float32)
    return cv2.distanceTransform(255 - hand, cv2.DIST_L2, 5)


def container_extent(reference: np.ndarray, cal: SceneCalibration, drop_xy: tuple[float, float], top_z: float
                     ) -> Box2D | None:
    """The extent [m] (axis-aligned, cell frame) of the flat container under ``drop_xy``, where the camera sees
    it in ``reference`` (an image before the demonstration), or ``None`` (no container there: the drop point
    lies on the table, or what is there is not seen).

    The container's top is the region of one flat colour around the drop point's pixel (a flood fill); its
    pixels' rays meet the plane ``top_z`` [m].
    """
    import cv2

    h, w = reference.shape[:2]
    u, v = project(cal, np.array([[drop_xy[0], drop_xy[1], top_z]]))[0]
    if not (0 <= u < w and 0 <= v < h):
        return None
    mask = np.zeros((h + 2, w + 2), np.uint8)
    d = (CONTAINER_FILL_DIFF,) * 3
    img = np.ascontiguousarray(reference)
    cv2.floodFill(img.copy(), mask, (int(round(u)), int(round(v))), (0, 0, 0), d, d,
                  4 | cv2.FLOODFILL_MASK_ONLY | cv2.FLOODFILL_FIXED_RANGE | (255 << 8))
    region = mask[1:-1, 1:-1]
    n = int(np.count_nonzero(region))
    if n < MIN_CONTAINER_PX or n > MAX_CONTAINER_SHARE * h * w:
        return None
    # the table's own colour around the drop point is no container
    table_like = np.allclose(reference[int(round(v)), int(round(u))].astype(float),
                             np.median(reference.reshape(-1, 3), axis=0), atol=CONTAINER_FILL_DIFF)
    if table_like:
        return None
    contours, _ = cv2.findContours(region, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    pts = np.vstack([c.reshape(-1, 2) for c in contours]).astype(float)
    xy = cal.pixel_to_plane(pts, top_z)
    box = Box2D((float(xy[:, 0].min()), float(xy[:, 0].max())), (float(xy[:, 1].min()), float(xy[:, 1].max())))
    return box if box.contains(*drop_xy) else None


__all__ = ["container_extent", "detect_scene", "face_area_px", "hand_distance", "project", "scene_visions"]
