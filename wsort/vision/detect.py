"""Object detection: cubes, balls and cylinders of every colour of a :class:`VisionConfig` in one pass over the ROI.

Shapes: a colour component whose top face is a square is a cube (below); one without a square top face is,
when the configuration looks for balls or cylinders (``shapes``), searched for discs (:mod:`wsort.vision.discs`: distance-transform cores, ray-cast radius), which are balls or
upright cylinders. Every detection carries its ``shape`` and apparent size ``size_px`` (a cube's top-face
edge, a disc's radius); :mod:`wsort.vision.sizes` adds the size in metres and the height through the
calibration.

Pipeline, per colour: HSV threshold (hue wrap through a look-up table), morphological open/close,
connected components. Inside each component the *top face* is kept: the pixels whose V is at least
``top_face_fraction`` of the component's bright level (its 90th percentile of V, robust and independent
of the lighting's brightness). Under flat shading the visible side faces share the hue but are clearly
darker, and the top face's centroid is the point the grasp needs; a silhouette with the sides is off by
several pixels. Each top-face blob is then checked against the expected cube area and shape (aspect ratio
of the minimum-area rectangle, solidity); a blob of about ``k`` cube areas is ``k`` touching cubes and is
split (:mod:`wsort.vision.split`). The centre is the centroid of the top-face pixels (sub-pixel, the
first image moments), the yaw comes from the minimum-area rectangle, modulo 90 deg.

Yaw in the table frame: with ``to_table`` the rectangle's edge direction is mapped through it; without,
the capture pose's axes are assumed (camera straight down, image up = +x, image left = +y, so
``dx = -dv``, ``dy = -du``: a mirror image, the sense of rotation flips).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.vision.discs import find_discs
from wsort.vision.masks import check_image, crop, hue_lut, to_hsv
from wsort.vision.mosaic import candidate, groups, layers
from wsort.vision.split import split_squares
from wsort.vision.thresholds import ColorRange, CubeShape, VisionConfig

PixelToTable = Callable[[np.ndarray], np.ndarray]

BRIGHT_PERCENTILE = 90.0  # a blob's bright level: this percentile of its V (the top face dominates a blob)
MIN_COMPONENT_FRACTION = 0.3  # colour components smaller than this x a cube's area are specks
IMAGE_TO_TABLE_AXES = np.array([[0.0, -1.0], [-1.0, 0.0]])  # (dx, dy) = M @ (du, dv) from the capture pose
SIDE_TOLERANCE = (0.8, 1.25)  # accepted rectangle sides / sqrt(area_px): a cube, not a piece of a larger patch
MAX_TOUCHING_CUBES = 6  # a blob of more cube areas than this is not a cluster of cubes (e.g. a pad)
YAW_PROBE_PX = 10.0  # length of the edge direction mapped through ``to_table`` [px]
CORNER_SLACK_PX = 1.0  # added to the corner limit: a pixel-centre hull misses a sharp corner by up to ~0.7 px
REPORT_FRACTION = 0.3  # top-face blobs smaller than this x a cube's area are specks, not reported as rejected


@dataclass(frozen=True)
class Detection:
    """One object found in an image.

    Attributes:
        color: Colour name from the vision configuration.
        u, v: Top-face (cube) or disc (ball, cylinder) centre [px], full-image OpenCV coordinates (integers at
            pixel centres).
        area_px: Top-face area [px] (a disc: its mask pixels within the radius).
        yaw_deg: Yaw of the cube in the table frame [deg], modulo 90, in [0, 90) (0 for a round object).
        table_xy: Table position (x, y) [m] in the base frame, when a pixel-to-table mapping was given (at the
            calibration's plane; :func:`wsort.vision.sizes.measure` moves it to the object's own height).
        shape: ``cube``, ``ball`` or ``cylinder``.
        size_px: Apparent size [px]: a cube's top-face edge (square root of its area), a disc's radius (mean
            of the middle 50 % of the rays cast from its centre).
        size_m: Edge of a cube, diameter of a ball or cylinder [m], through the calibration, as if it rested on
            the table (``None``: not measured).
        height_m: Height of its top above the table [m] from its apparent size and its kind's size (``None``:
            not measured); the top of a pile is the highest.
    """

    color: str
    u: float
    v: float
    area_px: float
    yaw_deg: float
    table_xy: tuple[float, float] | None = None
    shape: str = "cube"
    size_px: float = 0.0
    size_m: float | None = None
    height_m: float | None = None


@dataclass(frozen=True)
class Rejection:
    """A colour blob that was not taken for a cube, and why.

    Attributes:
        color: Colour name whose range holds the blob.
        u, v: Centroid of the blob's top-face pixels [px], full-image coordinates.
        area_px: Its top-face area [px].
        reason: Why it is not a cube's top face, e.g. ``"corners: 4 of 4 empty (round?)"``.
    """

    color: str
    u: float
    v: float
    area_px: float
    reason: str


@dataclass(frozen=True)
class DetectionReport:
    """Everything one pass of detection found: the cubes and the blobs it turned down.

    Attributes:
        detections: One per cube, as :func:`detect` returns them.
        rejected: Every colour blob of at least a third of a cube's area that was not taken for a cube.
    """

    detections: tuple[Detection, ...]
    rejected: tuple[Rejection, ...]


@dataclass(frozen=True)
class _Face:
    """A top face found in the image, before the mapping to the table."""

    color: str
    u: float
    v: float
    area_px: float
    edge: tuple[float, float]  # unit edge direction (du, dv) of the minimum-area rectangle
    shape: str = "cube"
    size_px: float = 0.0  # [px] top-face edge of a cube, radius of a disc


def _row_extremes(pts: np.ndarray) -> np.ndarray:
    """The first and last pixel of every image row of a pixel set (N, 2) in row-major order (as
    ``np.nonzero`` gives it): the same convex hull from ~2 sqrt(N) points instead of N."""
    rows = pts[:, 1]
    if len(pts) < 16 or not bool(np.all(rows[1:] >= rows[:-1])):
        return pts
    change = np.flatnonzero(rows[1:] != rows[:-1]) + 1
    starts = np.concatenate(([0], change))
    ends = np.concatenate((change - 1, [len(pts) - 1]))
    return np.concatenate((pts[starts], pts[ends]))


def shape_problem(points: np.ndarray, shape: CubeShape, sides: tuple[float, float] = SIDE_TOLERANCE
                  ) -> tuple[str | None, tuple[float, float]]:
    """Why a pixel set, shape (N, 2) (u, v), is not one cube's top face (``None``: it is one); and its edge (du, dv).

    A top face is a square of the expected edge ``sqrt(area_px)``: both sides of the minimum-area
    rectangle within ``sides`` (default :data:`SIDE_TOLERANCE`) of it, their ratio at most ``max_aspect``, every corner of the
    rectangle reached by the blob (within ``corner_fraction`` of the edge: a disc leaves ``0.21 d``
    empty), and solid (pixels / lattice-polygon count of the hull at least ``min_solidity``).
    """
    import cv2

    hull = cv2.convexHull(_row_extremes(points.astype(np.float32)))
    return hull_problem(hull, len(points), shape, sides)


def hull_problem(hull: np.ndarray, n_pixels: int, shape: CubeShape, sides: tuple[float, float] = SIDE_TOLERANCE
                 ) -> tuple[str | None, tuple[float, float]]:
    """:func:`shape_problem` of a pixel set given by its convex hull (``cv2.convexHull`` of the pixel centres,
    float32) and its pixel count."""
    import cv2

    rect = cv2.minAreaRect(hull)
    box = cv2.boxPoints(rect)
    (ax, ay), (bx, by) = box[:2].tolist()
    norm = math.hypot(bx - ax, by - ay)
    edge = ((bx - ax) / norm, (by - ay) / norm) if norm > 0 else (1.0, 0.0)
    # pixel centres span one pixel less than the face: add it back before comparing sides
    w, h = rect[1][0] + 1.0, rect[1][1] + 1.0
    side = math.sqrt(shape.area_px)
    lo, hi = sides[0] * side, sides[1] * side
    if not all(lo <= s <= hi for s in (w, h)):
        return f"sides {w:.1f} x {h:.1f} px, expected {lo:.1f}-{hi:.1f} (edge {side:.1f} px)", edge
    aspect = max(w, h) / min(w, h)
    if aspect > shape.max_aspect:
        return f"aspect {aspect:.2f} above {shape.max_aspect:g}", edge
    # each box corner's squared distance to its nearest hull vertex, (4, 1)
    nearest, _ = cv2.batchDistance(box, hull.reshape(-1, 2), cv2.CV_32F, normType=cv2.NORM_L2SQR, K=1)
    gaps = np.sqrt(nearest.ravel())  # (4,) [px]
    limit = shape.corner_fraction * side + CORNER_SLACK_PX
    empty = int(np.count_nonzero(gaps > limit))
    if empty:
        return (f"corners: {empty} of 4 empty (up to {float(gaps.max()):.1f} px from the blob, limit {limit:.1f}; "
                f"round or cut?)"), edge
    # Pick's theorem: a lattice polygon of area A and perimeter P holds about A + P/2 + 1 pixel centres
    solidity = n_pixels / (cv2.contourArea(hull) + cv2.arcLength(hull, True) / 2 + 1.0)
    if solidity < shape.min_solidity:
        return f"solidity {solidity:.2f} below {shape.min_solidity:g}", edge
    return None, edge


def _is_one_face(area_px: float, shape: CubeShape) -> bool:
    """Whether :func:`_faces_in_blob` takes a blob of this area for one face (no split, no area rejection)."""
    lo, hi = shape.area_ratio
    ratio = area_px / shape.area_px
    return lo <= ratio <= hi and max(1, int(round(ratio))) == 1


def _one_face(color: str, contour: np.ndarray, area: int, centroid: tuple[float, float], shape: CubeShape,
              rejected: list[Rejection] | None) -> list[_Face]:
    """:func:`_faces_in_blob` of a blob of one face's area, without the list of its pixels: the hull from its
    outer contour (the hull of the pixel centres has its corners on it), the centre from its pixel moments.
    ``contour`` and ``centroid`` are in image coordinates [px]."""
    import cv2

    hull = cv2.convexHull(contour.astype(np.float32))
    problem, edge = hull_problem(hull, area, shape)
    u, v = centroid
    if problem is None:
        return [_Face(color, u, v, float(area), edge, "cube", math.sqrt(area))]
    if rejected is not None:
        rejected.append(Rejection(color, u, v, float(area), problem))
    return []


def _faces_in_blob(color: str, points: np.ndarray, shape: CubeShape,
                   rejected: list[Rejection] | None = None, sides: tuple[float, float] = SIDE_TOLERANCE) -> list[_Face]:
    """The cubes in one top-face blob (pixel coordinates, shape (N, 2)): none, one, or several touching.

    Blobs turned down are appended to ``rejected`` with the reason, when it is given.
    """
    lo, hi = shape.area_ratio
    ratio = len(points) / shape.area_px

    def reject(pts: np.ndarray, reason: str) -> None:
        if rejected is not None:
            c = pts.mean(axis=0)
            rejected.append(Rejection(color, float(c[0]), float(c[1]), float(len(pts)), reason))

    if ratio < lo:
        reject(points, f"area {len(points)} px is {ratio:.2f} cube areas, below {lo:g} (expected {shape.area_px:.0f} px)")
        return []
    k = max(1, int(round(ratio)))
    if k == 1 and ratio > hi:
        reject(points, f"area {len(points)} px is {ratio:.2f} cube areas: above {hi:g} for one, too few for two")
        return []
    if k > MAX_TOUCHING_CUBES:
        reject(points, f"area {len(points)} px is {ratio:.1f} cube areas: more than {MAX_TOUCHING_CUBES} touching cubes")
        return []
    labels = split_squares(points, k) if k > 1 else None
    faces = []
    for j in range(k):
        part = points if labels is None else points[labels == j]
        of = f" (part {j + 1} of a blob of {k} cube areas)" if k > 1 else ""
        if len(part) == 0:
            continue
        if not lo <= len(part) / shape.area_px <= hi:
            reject(part, f"area {len(part)} px is {len(part) / shape.area_px:.2f} cube areas, outside {lo:g}-{hi:g}{of}")
            continue
        problem, edge = shape_problem(part, shape, sides)
        if problem is None:
            c = part.mean(axis=0)
            faces.append(_Face(color, float(c[0]), float(c[1]), float(len(part)), edge, "cube",
                               math.sqrt(len(part))))
        else:
            reject(part, problem + of)
    return faces


@dataclass(frozen=True)
class _Component:
    """One 8-connected component of a binary mask: its bounding box (x, y, w, h) [px], pixel count, its pixels
    over the box (bool), and, when it came without a labelling, its outer contour in mask coordinates."""

    box: tuple[int, int, int, int]
    area: int
    inside: np.ndarray
    contour: np.ndarray | None = None


def _components(mask: np.ndarray, min_area: float) -> list[_Component]:
    """The 8-connected components of a 0/nonzero uint8 mask of at least ``min_area`` pixels.

    Traced rather than labelled where that is exact: the top level of ``RETR_CCOMP`` holds one outer border
    per component, and when no two of their bounding boxes overlap, every nonzero pixel in a box is its own
    component's. That is the common case (cubes apart from each other), and several times cheaper than
    ``connectedComponentsWithStats``, which runs otherwise.
    """
    import cv2

    contours, hierarchy = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return []
    outer = [c for c, link in zip(contours, hierarchy[0], strict=True) if link[3] < 0]
    boxes = [cv2.boundingRect(c) for c in outer]
    if not _any_overlap(boxes):
        out = []
        for c, (x, y, w, h) in zip(outer, boxes, strict=True):
            pixels = mask[y:y + h, x:x + w]
            area = cv2.countNonZero(pixels)  # (no other component reaches into its box)
            if area >= min_area:
                out.append(_Component((x, y, w, h), area, pixels > 0, c))
        return out
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    out = []
    for i in range(1, n):
        x, y, w, h, area = stats[i].tolist()
        if area >= min_area:
            out.append(_Component((x, y, w, h), area, labels[y:y + h, x:x + w] == i))
    return out


def _any_overlap(boxes: Sequence[Sequence[int]]) -> bool:
    """Whether any two boxes (x, y, w, h) [px] share a pixel (a sweep along x)."""
    if len(boxes) < 2:
        return False
    order = sorted(tuple(b) for b in boxes)
    for i, (x, y, w, h) in enumerate(order):
        for x2, y2, _, h2 in order[i + 1:]:
            if x2 >= x + w:
                break
            if y2 < y + h and y < y2 + h2:
                return True
    return False


@functools.lru_cache(maxsize=64)
def _cached_lut(rng: ColorRange) -> np.ndarray:
    """:func:`hue_lut`, built once per range (a frozen, hashable dataclass)."""
    lut = hue_lut(rng)
    lut.setflags(write=False)
    return lut


def _bright_level(values: np.ndarray) -> float:
    """The BRIGHT_PERCENTILE of a 1-D array (np.partition: cheaper than np.percentile)."""
    k = int(BRIGHT_PERCENTILE / 100.0 * (len(values) - 1))
    return float(np.partition(values, k)[k])


def _faces_in_component(color: str, inside: np.ndarray, value: np.ndarray, offset: tuple[int, int],
                        shape: CubeShape, min_top: float, report: bool) -> tuple[list[_Face], list[Rejection]]:
    """The cube faces of one colour component (its pixels over its bounding box, bool; V over the same box;
    the box's position in the image [px]) and the top-face blobs it turned down (``report``: else none).

    The top face: the pixels whose V is at least ``top_face_fraction`` of the component's bright level; each
    of its blobs of at least ``min_top`` pixels is one face, several touching ones, or none.
    """
    import cv2

    bright = _bright_level(value[inside])
    top = (inside & (value >= shape.top_face_fraction * bright)).view(np.uint8)
    faces: list[_Face] = []
    turned_down: list[Rejection] = []
    rejected = turned_down if report else None
    for blob in _components(top, min_top):
        fx, fy = blob.box[0] + offset[0], blob.box[1] + offset[1]
        if _is_one_face(float(blob.area), shape):
            pixels = blob.inside.view(np.uint8)
            if blob.contour is not None:  # traced over the whole component's box
                contour = blob.contour + offset
            else:
                contour = np.concatenate(cv2.findContours(pixels, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)[0]) + (fx, fy)
            m = cv2.moments(pixels, binaryImage=True)
            centroid = (m["m10"] / m["m00"] + fx, m["m01"] / m["m00"] + fy)
            faces.extend(_one_face(color, contour, blob.area, centroid, shape, rejected))
            continue
        rows, cols = np.nonzero(blob.inside)
        points = np.empty((len(rows), 2))
        points[:, 0] = cols
        points[:, 1] = rows
        points += (fx, fy)
        faces.extend(_faces_in_blob(color, points, shape, rejected))
    return faces, turned_down


def find_faces(image: np.ndarray, cfg: VisionConfig,
               rejected: list[Rejection] | None = None) -> list[_Face]:
    """Top faces of every colour, in configuration order, each colour's sorted by (v, u).

    The full ROI is thresholded once with the loosest S/V bounds of all colours and traced (outer
    contours); the per-colour thresholds, morphology and labelling then run on each candidate's padded box
    alone, all boxes at once in a mosaic (:mod:`wsort.vision.mosaic`), and the top-face selection on each
    colour component's box. Blobs turned down are appended to ``rejected`` when it is given.
    """
    import cv2

    img = check_image(image)
    sub, (x0, y0, w, h) = crop(img, cfg.roi)
    hsv = to_hsv(sub)
    shape = cfg.cube
    colors = list(cfg.colors.items())
    if not colors:
        return []
    luts = [_cached_lut(rng) for _, rng in colors]
    loose = cv2.inRange(hsv, (0, min(r.smin for _, r in colors), min(r.vmin for _, r in colors)),
                        (255, max(r.smax for _, r in colors), max(r.vmax for _, r in colors)))
    contours, _ = cv2.findContours(loose, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    min_component = MIN_COMPONENT_FRACTION * shape.area_px * shape.area_ratio[0]
    min_face = shape.area_px * shape.area_ratio[0]
    min_top = min_face if rejected is None else min(min_face, REPORT_FRACTION * shape.area_px)
    pad = max(cfg.open_px, cfg.close_px, 1)
    candidates = []
    for cnt in contours:
        box = cv2.boundingRect(cnt)
        if box[2] * box[3] >= min_component:
            candidates.append(candidate(cnt, box, pad, (w, h)))
    round_shapes = [sh for sh in cfg.shapes if sh != "cube"]
    found: list[list[_Face]] = [[] for _ in colors]
    for group in groups(candidates, shape.area_px):
        for layer in layers(hsv, group, [rng for _, rng in colors], luts, cfg.open_px, cfg.close_px, min_component):
            name = colors[layer.color_index][0]
            for comp in _components(layer.mask, min_component):
                cx, cy, cw, ch = comp.box
                dx, dy = layer.to_roi(cx)
                offset = (cx + dx + x0, cy + dy + y0)
                v_sub = layer.value[cy:cy + ch, cx:cx + cw]
                here, turned_down = _faces_in_component(name, comp.inside, v_sub, offset, shape, min_top,
                                                        rejected is not None)
                if not here and round_shapes:  # no square top face: round objects?
                    here = _discs(name, comp.inside, v_sub, offset, turned_down, round_shapes)
                    if here:
                        turned_down = []
                found[layer.color_index].extend(here)
                if rejected is not None:
                    rejected.extend(turned_down)
    return [f for per_color in found for f in sorted(per_color, key=lambda f: (f.v, f.u))]


def _discs(color: str, inside: np.ndarray, value: np.ndarray, offset: tuple[int, int],
           rejected: list[Rejection], shapes: list[str]) -> list[_Face]:
    """The balls and cylinders of a colour component (its mask and V over its bounding box, the
    box's offset in the image [px]); a component with round cores that are not discs adds one rejection.

    The silhouette is searched (a ball's, or an upright cylinder's seen from nearly straight above: one seen
    obliquely shows its side, its silhouette is no disc, and it is not detected; a ball's bright cap is a disc
    too, so the flat top alone cannot tell a cylinder).
    """
    discs, turned = find_discs(inside.astype(np.uint8), value)
    kinds = [d.shape if len(shapes) > 1 else shapes[0] for d in discs]  # (one round shape looked for: that one)
    out = [_Face(color, d.u + offset[0], d.v + offset[1], d.area_px, (1.0, 0.0), shape, d.radius_px)
           for d, shape in zip(discs, kinds, strict=True)]
    if turned and not out:
        ys, xs = np.nonzero(inside)
        rejected.append(Rejection(color, float(xs.mean() + offset[0]), float(ys.mean() + offset[1]),
                                  float(len(xs)), "no square top face, and not a disc (its rays disagree)"))
    return out


def _yaw_deg(dx: float, dy: float) -> float:
    return math.degrees(math.atan2(dy, dx)) % 90.0


def _to_detections(faces: list[_Face], to_table: PixelToTable | None) -> list[Detection]:
    if not faces:
        return []
    if to_table is None:
        out = []
        for f in faces:
            dx, dy = IMAGE_TO_TABLE_AXES @ np.array(f.edge)
            out.append(Detection(f.color, f.u, f.v, f.area_px, _yaw_deg(float(dx), float(dy)) if f.shape == "cube"
                                 else 0.0, None, f.shape, f.size_px))
        return out
    centres = np.array([[f.u, f.v] for f in faces])
    probes = centres + YAW_PROBE_PX * np.array([f.edge for f in faces])
    xy = np.asarray(to_table(np.vstack([centres, probes])), dtype=float).reshape(-1, 2)
    n = len(faces)
    return [Detection(f.color, f.u, f.v, f.area_px,
                      _yaw_deg(float(xy[n + i, 0] - xy[i, 0]), float(xy[n + i, 1] - xy[i, 1])) if f.shape == "cube"
                      else 0.0, (float(xy[i, 0]), float(xy[i, 1])), f.shape, f.size_px)
            for i, f in enumerate(faces)]


def detect(image: np.ndarray, cfg: VisionConfig, to_table: PixelToTable | None = None) -> list[Detection]:
    """Find every cube of every configured colour.

    Args:
        image: RGB image, shape (H, W, 3), uint8.
        cfg: Vision configuration (ROI, colour ranges, cube shape).
        to_table: Optional mapping of pixels (u, v), shape (N, 2), to table positions (x, y) [m], shape (N, 2).

    Returns:
        One detection per cube, in configuration colour order, then by image row.

    Raises:
        InputError: The image is not (H, W, 3) or the ROI is empty / outside the image.
    """
    return _to_detections(find_faces(image, cfg), to_table)


def detect_all(image: np.ndarray, cfg: VisionConfig, to_table: PixelToTable | None = None) -> DetectionReport:
    """:func:`detect`, and every colour blob it turned down with the reason (for ``detect -v`` and tuning UIs).

    Args and errors as :func:`detect`; the rejected blobs are in colour order, then by image row.
    """
    rejected: list[Rejection] = []
    dets = _to_detections(find_faces(image, cfg, rejected), to_table)
    order = {name: i for i, name in enumerate(cfg.colors)}
    rejected.sort(key=lambda r: (order.get(r.color, len(order)), r.v, r.u))
    return DetectionReport(tuple(dets), tuple(rejected))
