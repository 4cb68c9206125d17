"""The scene camera's view for the learner: its image rectified onto the table, the hand, the containers.

Detection is the wrist camera's (:func:`wsort.vision.detect`, the same HSV ranges and face checks), run on the
image rectified onto the plane of the objects' top faces through the calibrated pose (:class:`TableView`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from wsort.calibration.scene import SceneCalibration
from wsort.config import Box2D, Cell
from wsort.vision import Detection, VisionConfig, detect

VIEW_RES = 0.001  # [m] a pixel of the rectified table view (the camera sees the table at 0.8-1.3 mm a pixel)
HAND_HSV_LOW = (5, 45, 110)  # OpenCV HSV (H 0-180): a skin tone, hue 10-40 deg, pale (below every colour's S floor)
HAND_HSV_HIGH = (20, 118, 255)
HAND_NEAR_PX = 30.0  # [px] an object this close to hand pixels is in the hand's reach
CONTAINER_FILL_DIFF = 14  # grey levels per channel: a container's top is one flat colour
MAX_CONTAINER_SHARE = 0.2  # of the image: a larger region from the drop point is the table, not a container
MIN_CONTAINER_PX = 40


def project(cal: SceneCalibration, points: np.ndarray) -> np.ndarray:
    """Pixels (u, v), shape (N, 2), of cell points (N, 3) [m] through the calibrated scene camera."""
    import cv2

    T_cell_to_camera = np.linalg.inv(cal.T_camera_to_cell)
    rvec, _ = cv2.Rodrigues(T_cell_to_camera[:3, :3])
    dist = np.array([cal.dist[0], cal.dist[1], 0.0, 0.0, 0.0])
    uv, _ = cv2.projectPoints(np.asarray(points, dtype=np.float64).reshape(-1, 3), rvec, T_cell_to_camera[:3, 3], cal.K,
                              dist)
    return uv.reshape(-1, 2)


@dataclass(frozen=True)
class TableView:
    """The scene camera's image rectified onto the plane of the objects' top faces, ``res`` [m] a pixel.

    A pinhole camera maps a plane to its image by a homography, so warping the image back through it gives a
    top-down view of that plane in which a cube's top face is an ``edge / res`` square wherever it lies: the
    wrist camera's detection (the same colour ranges and face checks) works unchanged, with one expected face
    area, and the perspective of an oblique camera (faces foreshortened and skewed towards the image's edges)
    is gone. Rectified pixel (u, v) is the table point ``x = x_max - v res``, ``y = y_max - u res``.

    Attributes:
        M_view_to_image: The homography from rectified pixels to camera pixels, shape (3, 3).
        A_view_to_table: Rectified pixels to table (x, y) [m] (affine), shape (3, 3).
        size: Rectified image (width, height) [px].
    """

    M_view_to_image: np.ndarray
    A_view_to_table: np.ndarray
    size: tuple[int, int]

    @classmethod
    def of(cls, cal: SceneCalibration, cell: Cell, z: float, res: float = VIEW_RES) -> TableView:
        t = cell.table
        A = np.array([[0.0, -res, t.x[1]], [-res, 0.0, t.y[1]], [0.0, 0.0, 1.0]])
        T = np.linalg.inv(cal.T_camera_to_cell)  # cell -> camera
        H_table_to_image = cal.K @ np.column_stack([T[:3, 0], T[:3, 1], T[:3, 2] * z + T[:3, 3]])
        w, h = round((t.y[1] - t.y[0]) / res), round((t.x[1] - t.x[0]) / res)
        return cls(H_table_to_image @ A, A, (w, h))

    def warp(self, image: np.ndarray) -> np.ndarray:
        """The rectified view of a camera image (RGB)."""
        import cv2

        return cv2.warpPerspective(image, self.M_view_to_image, self.size,
                                   flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_CONSTANT)

    def to_table(self, uv: np.ndarray) -> np.ndarray:
        """Table positions (x, y) [m], shape (N, 2), of rectified pixels (N, 2)."""
        uv = np.atleast_2d(np.asarray(uv, dtype=float))
        return uv @ self.A_view_to_table[:2, :2].T + self.A_view_to_table[:2, 2]


def scene_vision(vision: VisionConfig, view: TableView, cell: Cell, res: float = VIEW_RES) -> VisionConfig:
    """``vision`` for the rectified view: the whole view, a cube's top face ``(edge / res)^2`` px."""
    cube = dataclasses.replace(vision.cube, area_px=(cell.cube.edge / res) ** 2)
    return dataclasses.replace(vision, roi=(0, 0, view.size[0], view.size[1]), cube=cube)


def detect_scene(image: np.ndarray, view: TableView, vision: VisionConfig) -> list[Detection]:
    """The shared detection on the rectified view of a scene-camera image; table positions [m]."""
    return detect(view.warp(image), vision, to_table=view.to_table)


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


__all__ = ["TableView", "container_extent", "detect_scene", "hand_distance", "project", "scene_vision"]
