"""Automatic HSV thresholds from one image: model the background, find the cubes, fit a box to each colour.

1. Background: the table covers most of the ROI, whatever its colour or texture (grey, white, wood, a
   green mat). Each pixel's chroma is the point ``S (cos h, sin h)``; the background's is the median
   chroma of the ROI, and a pixel is a *candidate* when its chroma lies farther from it than
   :data:`CHROMA_NOISE_FACTOR` x the background's own spread (60th percentile of the distances) and at
   least :data:`MIN_CHROMA_DISTANCE`. Shadows and light gradients change V, not chroma; a saturated wooden
   table is simply a background far from grey.
2. Hue clusters: the candidates' hues, circular, each hue step the point (cos h, sin h) weighted by its
   pixel count, grouped by DBSCAN (scikit-learn) when closer than ``CLUSTER_EPS_DEG``.
3. Cubes, not blobs: in each cluster's mask every blob's top face (V at least ``top_face_fraction`` of its
   bright level) is checked as detection checks it (:func:`wsort.vision.detect.shape_problem`: sides,
   corners, area, touching cubes split). A cluster without one cube-shaped face is a distractor, a pad or
   a highlight: it is left out, and said so. The expected top-face area is ``cube_area_px`` when the
   geometry is known (camera pose and intrinsics, or a calibration, and the cube's edge: see
   :mod:`wsort.vision.geometry`); without it, the mode of the areas of the square blobs (a pair of touching
   cubes is a 2:1 rectangle and does not vote).
4. Ranges, from the cubes' top-face pixels only: the hue span (0.5-99.5 %), widened by ``margin_deg`` but
   never past half the gap to a neighbouring colour; then the S and V floors that keep 99.5 % of them and
   leave out the background's pixels of those hues (halfway between the background's 99.9th percentile and
   the cubes' 0.5th; where S alone cannot, e.g. green cubes on a green mat, the V floor is raised too).
5. Names: the nearest canonical hue (the cell's colours first); every colour in ``expected`` that is not
   found is named in a warning.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from wsort.vision.detect import SIDE_TOLERANCE, Rejection, _faces_in_blob, shape_problem
from wsort.vision.hues import (
    HUE_WHEEL_DEG,
    HueCluster,
    circ_diff,
    circ_mean,
    hue_clusters,
    name_clusters,
)
from wsort.vision.masks import DEG_PER_HUE_STEP, HUE_STEPS, check_image, color_mask, crop, to_hsv
from wsort.vision.split import split_squares
from wsort.vision.thresholds import DEFAULT_CUBE_AREA_PX, DEFAULT_ROI_PX, ColorRange, CubeShape, VisionConfig

log = logging.getLogger(__name__)

CHROMA_NOISE_FACTOR = 4.0  # candidates lie this many times the background's chroma spread from it
MIN_CHROMA_DISTANCE = 30.0  # ... and at least this far [S units, 0-255]: a grey table's noise is ~5
DARK_FRACTION_OF_BACKGROUND = 0.15  # pixels darker than this x the background's median V: hue is noise
VMIN_FRACTION_OF_BACKGROUND = 0.2  # the V floor: at most this x the background's median V (dim light holds)
TOP_FACE_FRACTION = 0.85  # as CubeShape.top_face_fraction, for the faces used to fit the ranges
FACE_PERCENTILE = 0.5  # a range keeps the cubes' top-face pixels from this percentile to 100 - it [%]
BACKGROUND_PERCENTILE = 99.9  # the background's S (or V) level a floor must stay above [%]
BACKGROUND_HUE_SLACK_DEG = 6.0  # background pixels this close to a range's hues count against its floors
CANDIDATE_OPENING_FRACTION = 1 / 6  # candidates are opened with a square this x the expected edge [px]
FIRST_PASS_SOLIDITY = 0.75  # the first pass sees the candidates' ragged rims: looser than detection ...
FIRST_PASS_CORNER_FRACTION = 0.2  # ... (the second pass, on the fitted ranges, checks as detection does)
FIRST_PASS_SIDES = (0.75, 1.4)  # ... and their rims make faces a pixel or two wider each side
MIN_CORE_PIXELS = 20  # a face's core smaller than this: the whole face is used
BACKGROUND_DILATION_FRACTION = 0.25  # the background starts this x the edge away from the cubes' blobs
MIN_BACKGROUND_PIXELS = 50  # fewer background pixels of a range's hues than this: the table's median S bounds it
DEFAULT_MIN_PIXELS = 80  # smallest hue cluster without geometry [px] (a far camera's top face is ~400 px)
MIN_PIXELS_FRACTION = 0.25  # with geometry: smallest hue cluster, x the expected top-face area
MODE_BANDWIDTH = 0.08  # kernel width of the log-area mode of square blobs [ln px]
SQUARE_MAX_ASPECT = 1.25  # a blob votes for the cube size when its rectangle is this square ...
SQUARE_MIN_FILL = 0.72  # ... and it fills this much of it (the candidates' faces carry a blurred rim)
SQUARE_MIN_SOLIDITY = 0.75  # ... and is this solid (a far camera's 24 px face with its rim: ~0.83)
AREA_REFIT_TOLERANCE = 0.05  # without geometry: re-tune when the detected faces differ this much from the mode
MIN_SQUARE_AREA_PX = 64.0  # smallest blob that votes for the cube size [px] (an 8 px square)


@dataclass(frozen=True)
class ColorReport:
    """What auto-tuning found for one colour.

    Attributes:
        name: Colour name (nearest canonical hue).
        range: The chosen HSV range.
        mean_hue_deg: Circular mean hue of the cubes' top-face pixels [deg].
        span_deg: (low, high) hues those pixels cover (0.5-99.5 %) [deg].
        pixels: Pixels in the ROI inside the chosen range.
        margin_deg: Angular distance from the range's nearer edge to the nearest other colour's span
            [deg] (``None`` with a single colour).
        nearest: Name of that nearest other colour.
        canonical_deg: Distance of the mean hue to its name's canonical hue [deg].
        cubes: Cube top faces of this colour the range was fitted to.
    """

    name: str
    range: ColorRange
    mean_hue_deg: float
    span_deg: tuple[float, float]
    pixels: int
    margin_deg: float | None
    nearest: str | None
    canonical_deg: float
    cubes: int = 0


@dataclass(frozen=True)
class AutoTuneReport:
    """The evidence behind an auto-tuned configuration.

    Attributes:
        colors: One report per colour found, in hue order.
        background_s: Median saturation of the ROI (0-255).
        background_s_p95: 95th percentile of the ROI's saturation (0-255).
        background_v: Median value of the ROI (0-255).
        saturation_cut: Chroma distance from the background above which pixels were clustered [S units].
        cube_area_px: Expected top-face area of one cube [px].
        warnings: Anything a person should look at (missing colours by name, clusters left out).
        background_hue_deg: Hue of the background's median chroma [deg].
        background_chroma: Its length [S units, 0-255] (a grey table ~5, a wooden one ~120).
        area_source: Where ``cube_area_px`` came from (``"geometry"``, ``"mode of N square blobs"``, ...).
        left_out: Hue clusters that held no cube, with why.
    """

    colors: tuple[ColorReport, ...]
    background_s: float
    background_s_p95: float
    background_v: float
    saturation_cut: float
    cube_area_px: float
    warnings: tuple[str, ...] = ()
    background_hue_deg: float = 0.0
    background_chroma: float = 0.0
    area_source: str = "default"
    left_out: tuple[str, ...] = ()


def _top_faces(mask: np.ndarray, value: np.ndarray, min_px: int) -> list[np.ndarray]:
    """Top-face pixel sets (u, v) in ROI coordinates, shape (N, 2), of a mask's blobs (as detection selects them)."""
    import cv2

    out = []
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    for i in range(1, n):
        if stats[i, cv2.CC_STAT_AREA] < min_px:
            continue
        x, y, w, h = (int(stats[i, j]) for j in range(4))
        inside = labels[y:y + h, x:x + w] == i
        vs = value[y:y + h, x:x + w]
        bright = float(np.percentile(vs[inside], 90))
        top = (inside & (vs >= TOP_FACE_FRACTION * bright)).astype(np.uint8)
        m, tl, ts, _ = cv2.connectedComponentsWithStats(top, connectivity=8)
        for t in range(1, m):
            if ts[t, cv2.CC_STAT_AREA] >= min_px:
                rows, cols = np.nonzero(tl == t)
                out.append(np.stack([cols + x, rows + y], axis=1).astype(np.float64))
    return out


def _square_area(points: np.ndarray) -> float | None:
    """The area [px] of a blob that is a filled square of any size, else ``None`` (it does not vote)."""
    import cv2

    if len(points) < MIN_SQUARE_AREA_PX:
        return None
    rect = cv2.minAreaRect(points.astype(np.float32))
    w, h = rect[1][0] + 1.0, rect[1][1] + 1.0
    if max(w, h) / min(w, h) > SQUARE_MAX_ASPECT or len(points) / (w * h) < SQUARE_MIN_FILL:
        return None
    problem, _ = shape_problem(points, CubeShape(area_px=float(len(points)), min_solidity=SQUARE_MIN_SOLIDITY))
    return float(len(points)) if problem is None else None


def _area_mode(areas: Sequence[float]) -> float:
    """The densest area [px] of a sample: a Gaussian kernel density over ln(area)."""
    la = np.log(np.asarray(areas, dtype=float))
    grid = np.linspace(la.min() - 0.2, la.max() + 0.2, 400)
    dens = np.exp(-0.5 * ((grid[:, None] - la[None, :]) / MODE_BANDWIDTH) ** 2).sum(axis=1)
    peak = grid[int(np.argmax(dens))]
    near = la[np.abs(la - peak) < 2 * MODE_BANDWIDTH]
    return float(np.exp(np.median(near)))


def _floors(face_s: np.ndarray, face_v: np.ndarray, bg_s: np.ndarray, bg_v: np.ndarray, table_s: float,
            v_guard: float) -> tuple[int, int, str | None]:
    """S and V floors that keep the faces' pixels and leave the background's (of the same hues) out.

    The S floor aims at the middle between the table's saturation and the cubes' typical (median) one:
    a blurred, JPEG-smeared edge crosses that level where the face really ends (half coverage), so the
    face keeps its true size. It is then kept above the background's 99.9th percentile of the same hues
    and below the cubes' 0.5th percentile (no holes); where both cannot hold, the V floor is raised until
    the background left is less saturated than the cubes.

    Returns (smin, vmin, problem): ``problem`` says why no floor separates them, else ``None``.
    """
    f_med = float(np.median(face_s))
    f_s = float(np.percentile(face_s, FACE_PERCENTILE))
    f_v = float(np.percentile(face_v, FACE_PERCENTILE))
    vmin = int(round(min(v_guard, f_v / 2)))
    target = (table_s + f_med) / 2

    def bg_level(values: np.ndarray) -> float:
        return float(np.percentile(values, BACKGROUND_PERCENTILE)) if values.size >= MIN_BACKGROUND_PIXELS else 0.0

    def pick(b_s: float) -> int:
        return int(math.ceil(min(max(target, b_s + 1.0), f_s)))

    b_s = bg_level(bg_s[bg_v >= vmin])
    if b_s < f_s:
        return pick(b_s), vmin, None
    # S alone does not separate them: raise the V floor until the background left has less saturation
    for v1 in range(vmin, int(f_v) + 1, 2):
        b_s1 = bg_level(bg_s[bg_v >= v1])
        if b_s1 < f_s:
            return pick(b_s1), int(round((v1 + f_v) / 2)), None
    return int(math.floor(f_s)), vmin, (f"its pixels overlap the background's in S and V (cubes S >= {f_s:.0f}, "
                                        f"background up to {b_s:.0f}): expect rejected blobs")


def _dilation(area_px: float) -> int:
    """Odd kernel size [px] separating the background from the cubes' blobs."""
    return max(5, int(BACKGROUND_DILATION_FRACTION * math.sqrt(area_px)) | 1)


def _cube_faces(masks: Sequence[np.ndarray], value: np.ndarray, cube: CubeShape, min_px: int,
                sides: tuple[float, float] = SIDE_TOLERANCE) -> list[tuple[list[np.ndarray], list[str]]]:
    """Per mask: the pixel sets (ROI coordinates, (N, 2)) of its cube top faces, and why other blobs are not cubes."""
    out = []
    for m in masks:
        cubes_pts: list[np.ndarray] = []
        reasons: list[str] = []
        for pts in _top_faces(m, value, min_px):
            rej: list[Rejection] = []
            found = _faces_in_blob("?", pts, cube, rej, sides)
            if found:
                labels = split_squares(pts, len(found)) if len(found) > 1 else np.zeros(len(pts), int)
                # a part the split turned down is not a face: keep only the parts whose centroid was accepted
                for j in range(max(labels.max() + 1, 1)):
                    part = pts[labels == j]
                    if len(part) and any(abs(f.u - part[:, 0].mean()) < 0.01 and abs(f.v - part[:, 1].mean()) < 0.01
                                         for f in found):
                        cubes_pts.append(part)
            reasons.extend(r.reason for r in rej)
        out.append((cubes_pts, reasons))
    return out


def auto_tune(image: np.ndarray, roi: tuple[int, int, int, int] | None = None, *,
              canonical_hues: Mapping[str, float] | None = None, margin_deg: float = 12.0,
              min_pixels: int | None = None, shape: CubeShape | None = None, cube_area_px: float | None = None,
              expected: Sequence[str] = ()) -> tuple[VisionConfig, AutoTuneReport]:
    """Find the HSV thresholds of every cube colour present in an image.

    Args:
        image: RGB image, shape (H, W, 3), uint8.
        roi: Region of interest (x, y, w, h) [px]; default :data:`DEFAULT_ROI_PX`.
        canonical_hues: Name -> hue [deg] used to name the colours; default :data:`HUE_WHEEL_DEG`.
        margin_deg: Widening of each colour's hue span on each side [deg], capped at half the gap to the
            neighbouring colour.
        min_pixels: Smallest hue cluster [px]; default a quarter of the expected top face (80 without).
        shape: Cube shape limits to keep (its ``area_px`` is replaced).
        cube_area_px: Expected top-face area of one cube [px] from the geometry
            (:func:`wsort.vision.geometry.cube_area_from_pose`); ``None``: the mode of square blobs.
        expected: Colours the cell expects; each one not found is named in a warning.

    Returns:
        The configuration and the report behind it.

    Raises:
        DetectionError: No cube of any colour was found in the ROI.
        InputError: The image or ROI is invalid.
    """
    import cv2

    from wsort.errors import DetectionError

    img = check_image(image)
    sub, used_roi = crop(img, DEFAULT_ROI_PX if roi is None else roi)
    hsv = to_hsv(sub)
    hue, sat, val = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    s_f = sat.astype(np.float32)
    ang = hue.astype(np.float32) * np.float32(math.radians(DEG_PER_HUE_STEP))
    ca, cb = s_f * np.cos(ang), s_f * np.sin(ang)
    a0, b0 = float(np.median(ca)), float(np.median(cb))
    dist = np.hypot(ca - a0, cb - b0)
    spread = float(np.percentile(dist, 60))
    cut = max(CHROMA_NOISE_FACTOR * spread, MIN_CHROMA_DISTANCE)
    bg_v = float(np.median(val))
    cand = (dist > cut) & (val >= DARK_FRACTION_OF_BACKGROUND * bg_v)
    # thin structures (a mat's grid lines, wood grain, JPEG rims) are not cubes: an opening a sixth of an
    # edge wide removes them before they chain the cubes' hues to the table's
    edge_px = math.sqrt(cube_area_px if cube_area_px is not None else DEFAULT_CUBE_AREA_PX)
    k_open = max(3, int(round(CANDIDATE_OPENING_FRACTION * edge_px)) | 1)
    cand = cv2.morphologyEx(cand.astype(np.uint8), cv2.MORPH_OPEN, np.ones((k_open, k_open), np.uint8)) > 0
    base = shape if shape is not None else CubeShape()
    min_px = int(min_pixels) if min_pixels is not None else (
        int(MIN_PIXELS_FRACTION * cube_area_px) if cube_area_px is not None else DEFAULT_MIN_PIXELS)
    clusters = hue_clusters(hue[cand], max(min_px, 1))
    if not clusters:
        raise DetectionError(f"auto-tune: no colour stands out of the background in ROI {used_roi} "
                             f"(no hue cluster of {min_px} px farther than {cut:.0f} from the table's chroma)")
    kernel = np.ones((3, 3), np.uint8)
    masks, faces_per = [], []
    for c in clusters:
        lut = np.zeros(HUE_STEPS, np.uint8)
        lut[c.steps] = 255
        m = cv2.LUT(np.ascontiguousarray(hue), lut)
        m[~cand] = 0
        m = cv2.morphologyEx(m, cv2.MORPH_OPEN, kernel)
        masks.append(m)
        faces_per.append(_top_faces(m, val, max(min_px // 2, 8)))

    warnings: list[str] = []
    if cube_area_px is not None:
        area, area_source = float(cube_area_px), "geometry"
    else:
        votes = [a for faces in faces_per for f in faces if (a := _square_area(f)) is not None]
        if votes:
            # then tune as with geometry, the mode standing in for it (the openings and the smallest cluster
            # scale with the cube)
            mode = _area_mode(votes)
            cfg, rep = auto_tune(image, roi, canonical_hues=canonical_hues, margin_deg=margin_deg,
                                 min_pixels=min_pixels, shape=shape, cube_area_px=mode, expected=expected)
            # the candidates' faces are not quite what detection sees: once more with the median detected face
            from wsort.vision.detect import detect

            seen = [d.area_px for d in detect(image, cfg)]
            if seen and abs(float(np.median(seen)) / mode - 1) > AREA_REFIT_TOLERANCE:
                cfg, rep = auto_tune(image, roi, canonical_hues=canonical_hues, margin_deg=margin_deg,
                                     min_pixels=min_pixels, shape=shape, cube_area_px=float(np.median(seen)),
                                     expected=expected)
            return cfg, dataclasses.replace(rep, area_source=f"mode of {len(votes)} square blobs, refined on "
                                                             f"{len(seen)} detected faces")
        else:
            area, area_source = DEFAULT_CUBE_AREA_PX, "default (no square blob)"
            warnings.append(f"no square blob found; cube area left at {DEFAULT_CUBE_AREA_PX:.0f} px")
    cube = CubeShape(area, base.area_ratio, base.max_aspect, base.min_solidity, base.top_face_fraction,
                     base.corner_fraction)

    # the cubes of each cluster, and the clusters that hold none
    kept: list[tuple[HueCluster, np.ndarray, int]] = []  # cluster, its cubes' top-face pixels (N, 2), cubes
    left_out: list[str] = []
    blob_mask: np.ndarray = np.zeros(hue.shape, np.uint8)
    loose = dataclasses.replace(cube, min_solidity=min(cube.min_solidity, FIRST_PASS_SOLIDITY),
                                corner_fraction=max(cube.corner_fraction, FIRST_PASS_CORNER_FRACTION))
    for c, m, (cubes_pts, reasons) in zip(clusters, masks, _cube_faces(masks, val, loose, max(min_px // 2, 8),
                                                                                FIRST_PASS_SIDES),
                                          strict=True):
        if cubes_pts:
            kept.append((c, np.vstack(cubes_pts), len(cubes_pts)))
            blob_mask = cv2.bitwise_or(blob_mask, m)
        else:
            why = reasons[0] if reasons else "no blob of a top face's size"
            left_out.append(f"hue {c.mean_deg:.0f} deg ({c.pixels} px): no cube-shaped blob ({why})")
    if not kept:
        raise DetectionError(f"auto-tune: no cube-shaped blob of any colour in ROI {used_roi} "
                             f"(expected top face {area:.0f} px, {area_source}); " + "; ".join(left_out[:3]))
    grow = np.ones((_dilation(area), _dilation(area)), np.uint8)
    bg = cv2.dilate(blob_mask, grow) == 0
    canonical = dict(HUE_WHEEL_DEG if canonical_hues is None else canonical_hues)
    reports, names, spans, problems = _fit_ranges(hsv, [(pts, n_) for _c, pts, n_ in kept], bg, canonical,
                                                  margin_deg, bg_v)
    # second pass: the faces each first range really holds (a distractor or a finger that the candidates' masks
    # joined to a cube's blob is gone now), refitted the same way
    masks2 = [cv2.morphologyEx(color_mask(hsv, r.range), cv2.MORPH_OPEN, kernel) for r in reports]
    faces2 = _cube_faces(masks2, val, cube, max(min_px // 2, 8))
    confirmed = [i for i, (f, _) in enumerate(faces2) if f]
    for i, (f, reasons2) in enumerate(faces2):
        if not f:  # only the first pass's looser checks took it for a cube
            left_out.append(f"hue {reports[i].mean_hue_deg:.0f} deg: no cube-shaped blob in its fitted range "
                            f"({reasons2[0] if reasons2 else 'no blob of a top face size'})")
    if confirmed:
        blob2: np.ndarray = np.zeros(hue.shape, np.uint8)
        for i in confirmed:
            blob2 = cv2.bitwise_or(blob2, masks2[i])
        bg2 = cv2.dilate(blob2, grow) == 0
        reports, names, spans, problems = _fit_ranges(hsv, [(np.vstack(faces2[i][0]), len(faces2[i][0]))
                                                            for i in confirmed], bg2, canonical, margin_deg, bg_v)
    else:
        raise DetectionError(f"auto-tune: no cube-shaped blob of any colour in ROI {used_roi} "
                             f"(expected top face {area:.0f} px, {area_source}); " + "; ".join(left_out[:3]))
    name_warnings = name_clusters([sp[0] for sp in spans], canonical)[2]
    warnings += name_warnings
    warnings += problems
    for name in expected:
        if name not in names:
            warnings.append(f"{name}: expected by the cell but not in this image (no cube of its hue found); "
                            f"tune it on an image that shows one")
    warnings += [f"left out {w}" for w in left_out]
    cfg = VisionConfig(roi=used_roi, colors={r.name: r.range for r in reports}, cube=cube)
    for w in warnings:
        log.warning(w)
    bg_hue = math.degrees(math.atan2(b0, a0)) % 360.0
    return cfg, AutoTuneReport(tuple(reports), float(np.median(sat)), float(np.percentile(sat, 95)), bg_v, cut,
                               area, tuple(warnings), round(bg_hue, 1), round(math.hypot(a0, b0), 1), area_source,
                               tuple(left_out))


def _fit_ranges(hsv: np.ndarray, faces: list[tuple[np.ndarray, int]], bg: np.ndarray,
                canonical: Mapping[str, float], margin_deg: float, bg_v: float
                ) -> tuple[list[ColorReport], list[str], list[tuple[float, float, float]], list[str]]:
    """One range per colour from its cubes' top-face pixels ``faces`` ((N, 2) ROI pixels, cube count).

    Returns the reports, names and hue spans (mean, low, high) [deg] in hue order, and the floors' problems.
    """
    hue, sat, val = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    import cv2

    # each face's core (2 px in from its edge: blur and JPEG smear the edge's hue and saturation)
    cores = []
    for pts, n_ in faces:
        m = np.zeros(hue.shape, np.uint8)
        m[pts[:, 1].astype(int), pts[:, 0].astype(int)] = 1
        rows, cols = np.nonzero(cv2.erode(m, np.ones((5, 5), np.uint8)))
        cores.append((np.stack([cols, rows], axis=1) if rows.size >= MIN_CORE_PIXELS else pts, n_))
    faces = cores
    # hue spans of the cubes' top faces (offsets from their circular mean)
    spans = []
    for pts, _n in faces:
        hs = hue[pts[:, 1].astype(int), pts[:, 0].astype(int)].astype(float) * DEG_PER_HUE_STEP
        mean = circ_mean(hs)
        offs = np.array([circ_diff(h, mean) for h in hs])
        lo_off, hi_off = np.percentile(offs, [FACE_PERCENTILE, 100 - FACE_PERCENTILE])
        half = DEG_PER_HUE_STEP / 2
        spans.append((mean, (mean + lo_off - half) % 360.0, (mean + hi_off + half) % 360.0))
    order = sorted(range(len(faces)), key=lambda i: spans[i][0])
    faces = [faces[i] for i in order]
    spans = [spans[i] for i in order]
    names, canon_d, _ = name_clusters([sp[0] for sp in spans], canonical)
    bg_h = hue[bg].astype(float) * DEG_PER_HUE_STEP
    bg_s, bg_vals = sat[bg], val[bg]
    table_s = float(np.median(sat[bg])) if bg.any() else float(np.median(sat))
    n = len(faces)
    reports: list[ColorReport] = []
    problems: list[str] = []
    # a coloured table (wood, a green mat) is a neighbour too: no margin reaches past half the gap to it
    others = [(sp[1], sp[2]) for sp in spans]
    if bg.any() and float(np.hypot(np.mean(bg_s * np.cos(np.radians(bg_h))),
                                   np.mean(bg_s * np.sin(np.radians(bg_h))))) > MIN_CHROMA_DISTANCE:
        bmean = circ_mean(bg_h)
        boffs = (bg_h - bmean + 180.0) % 360.0 - 180.0
        b_lo, b_hi = np.percentile(boffs, [2, 98])
        others.append(((bmean + b_lo) % 360.0, (bmean + b_hi) % 360.0))
    for i, ((pts, ncubes), (mean, lo, hi)) in enumerate(zip(faces, spans, strict=True)):
        m_lo = m_hi = margin_deg
        for j, (o_lo, o_hi) in enumerate(others):
            if j == i:
                continue
            m_lo = min(m_lo, ((lo - o_hi) % 360.0) / 2)
            m_hi = min(m_hi, ((o_lo - hi) % 360.0) / 2)
        hmin, hmax = (lo - m_lo) % 360.0, (hi + m_hi) % 360.0
        probe = ColorRange(round(float((hmin - BACKGROUND_HUE_SLACK_DEG) % 360.0), 2),
                           round(float((hmax + BACKGROUND_HUE_SLACK_DEG) % 360.0), 2))
        near = np.array([probe.contains_hue(h) for h in range(360)])[np.floor(bg_h).astype(int) % 360]
        fs = sat[pts[:, 1].astype(int), pts[:, 0].astype(int)]
        fv = val[pts[:, 1].astype(int), pts[:, 0].astype(int)]
        smin, vmin, problem = _floors(fs, fv, bg_s[near], bg_vals[near], table_s, VMIN_FRACTION_OF_BACKGROUND * bg_v)
        if problem is not None:
            problems.append(f"{names[i]}: {problem}")
        rng = ColorRange(round(float(hmin), 2), round(float(hmax), 2), smin, 255, vmin, 255)
        margin, nearest = None, None
        if n > 1:
            cands = [((spans[j][1] - rng.hmax_deg) % 360.0, j) for j in range(n) if j != i]
            cands += [((rng.hmin_deg - spans[j][2]) % 360.0, j) for j in range(n) if j != i]
            margin_f, j = min(cands)
            margin, nearest = round(float(margin_f), 2), names[j]
        pixels = int(cv2.countNonZero(color_mask(hsv, rng)))
        reports.append(ColorReport(names[i], rng, round(mean, 2), (round(lo, 2), round(hi, 2)), pixels, margin,
                                   nearest, round(canon_d[i], 2), ncubes))
    return reports, names, spans, problems
