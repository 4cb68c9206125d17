"""Automatic HSV thresholds from one image: cluster the saturated pixels' hues and fit a range to each.

1. Background: the ROI is mostly unsaturated table, so its median S and V are the background's levels
   and its 95th percentile of S bounds the background's saturation.
2. Saturated pixels: S above both the background bound + a margin and Otsu's split of the S histogram.
3. Hue clusters: hue is circular, so each hue step becomes the point (cos h, sin h) weighted by its pixel
   count, and DBSCAN (scikit-learn) groups steps closer than ``CLUSTER_EPS_DEG``; groups holding fewer
   than ``min_pixels`` are noise. Each cluster is named after the nearest canonical hue.
4. Ranges: a cluster's hue span, widened by ``margin_deg`` on each side but never past half the gap to
   the neighbouring cluster, so every range holds its own pixels and excludes every other cluster's.
5. Floors: ``smin`` halfway between the background's saturation bound and the cluster's 1st percentile
   (so warmer or colder light, which tints the table, stays out); ``vmin`` a fraction of the background V
   (rejects near-black pixels whose hue is noise, and still holds the cubes in much dimmer light).
6. The expected cube area is the median top-face area of the clusters' blobs.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wsort.vision.masks import DEG_PER_HUE_STEP, HUE_STEPS, check_image, color_mask, crop, to_hsv
from wsort.vision.thresholds import DEFAULT_CUBE_AREA_PX, DEFAULT_ROI_PX, ColorRange, CubeShape, VisionConfig

log = logging.getLogger(__name__)

# canonical hues [deg] used to name clusters (a cell's own colours take precedence, see auto_tune)
HUE_WHEEL_DEG: dict[str, float] = {"red": 0.0, "orange": 30.0, "yellow": 60.0, "green": 120.0, "cyan": 180.0,
                                   "blue": 240.0, "magenta": 300.0}
CLUSTER_EPS_DEG = 6.0  # hue steps closer than this chain into one cluster [deg]
SATURATION_MARGIN = 30  # saturated pixels are this far above the background's 95th percentile of S
VMIN_FRACTION_OF_BACKGROUND = 0.2  # vmin = this x the background's median V
DARK_FRACTION_OF_BACKGROUND = 0.15  # pixels darker than this x background V are left out of the clustering
TOP_FACE_FRACTION = 0.85  # as CubeShape.top_face_fraction, for the area estimate


@dataclass(frozen=True)
class ColorReport:
    """What auto-tuning found for one colour.

    Attributes:
        name: Colour name (nearest canonical hue).
        range: The chosen HSV range.
        mean_hue_deg: Circular mean hue of the cluster [deg].
        span_deg: (low, high) hues the cluster's pixels cover [deg].
        pixels: Pixels in the ROI inside the chosen range.
        margin_deg: Angular distance from the range's nearer edge to the nearest other cluster's pixels
            [deg] (``None`` with a single colour).
        nearest: Name of that nearest other colour.
        canonical_deg: Distance of the cluster's mean hue to its name's canonical hue [deg].
    """

    name: str
    range: ColorRange
    mean_hue_deg: float
    span_deg: tuple[float, float]
    pixels: int
    margin_deg: float | None
    nearest: str | None
    canonical_deg: float


@dataclass(frozen=True)
class AutoTuneReport:
    """The evidence behind an auto-tuned configuration.

    Attributes:
        colors: One report per colour found, in hue order.
        background_s: Median saturation of the ROI (0-255).
        background_s_p95: 95th percentile of the ROI's saturation (0-255).
        background_v: Median value of the ROI (0-255).
        saturation_cut: S above which pixels were clustered (0-255).
        cube_area_px: Estimated top-face area of one cube [px].
        warnings: Anything a person should look at.
    """

    colors: tuple[ColorReport, ...]
    background_s: float
    background_s_p95: float
    background_v: float
    saturation_cut: float
    cube_area_px: float
    warnings: tuple[str, ...] = ()


def _circ_diff(a: float, b: float) -> float:
    """Signed smallest angle a - b [deg], in (-180, 180]."""
    d = (a - b) % 360.0
    return d - 360.0 if d > 180.0 else d


def _otsu(values: np.ndarray) -> float:
    import cv2

    if values.size == 0:
        return 0.0
    t, _ = cv2.threshold(values.reshape(-1, 1).astype(np.uint8), 0, 255, cv2.THRESH_BINARY + cv2.THRESH_OTSU)
    return float(t)


def _name_clusters(means: list[float], canonical: Mapping[str, float]) -> tuple[list[str], list[float], list[str]]:
    names, dists, warnings = [], [], []
    for m in means:
        name, d = min(((n, abs(_circ_diff(m, h))) for n, h in canonical.items()), key=lambda t: t[1])
        names.append(name)
        dists.append(d)
    for name in set(names):
        idx = [i for i, n in enumerate(names) if n == name]
        if len(idx) > 1:
            idx.sort(key=lambda i: dists[i])
            for extra, i in enumerate(idx[1:], start=2):
                names[i] = f"{name}_{extra}"
            warnings.append(f"{len(idx)} hue clusters are nearest to {name!r}; named {', '.join(names[i] for i in idx)}")
    return names, dists, warnings


def auto_tune(image: np.ndarray, roi: tuple[int, int, int, int] | None = None, *,
              canonical_hues: Mapping[str, float] | None = None, margin_deg: float = 12.0,
              min_pixels: int | None = None, shape: CubeShape | None = None) -> tuple[VisionConfig, AutoTuneReport]:
    """Find the HSV thresholds of every colour present in an image.

    Args:
        image: RGB image, shape (H, W, 3), uint8.
        roi: Region of interest (x, y, w, h) [px]; default :data:`DEFAULT_ROI_PX`.
        canonical_hues: Name -> hue [deg] used to name the clusters; default :data:`HUE_WHEEL_DEG`.
        margin_deg: Widening of each cluster's hue span on each side [deg], capped at half the gap to the
            neighbouring cluster.
        min_pixels: Smallest cluster [px]; default a quarter of the default cube area.
        shape: Cube shape limits to keep (its ``area_px`` is replaced by the estimate).

    Returns:
        The configuration and the report behind it.

    Raises:
        DetectionError: No saturated colour cluster was found in the ROI.
        InputError: The image or ROI is invalid.
    """
    import cv2
    from sklearn.cluster import DBSCAN

    from wsort.errors import DetectionError

    img = check_image(image)
    sub, used_roi = crop(img, DEFAULT_ROI_PX if roi is None else roi)
    hsv = to_hsv(sub)
    s = hsv[..., 1].ravel()
    v = hsv[..., 2].ravel()
    bg_s, bg_s95, bg_v = float(np.median(s)), float(np.percentile(s, 95)), float(np.median(v))
    s_cut = max(bg_s95 + SATURATION_MARGIN, _otsu(s))
    sat = (s > s_cut) & (v >= DARK_FRACTION_OF_BACKGROUND * bg_v)
    hue_steps = hsv[..., 0].ravel()[sat]
    counts = np.bincount(hue_steps, minlength=HUE_STEPS)
    steps = np.nonzero(counts)[0]
    min_px = int(min_pixels) if min_pixels is not None else int(DEFAULT_CUBE_AREA_PX / 4)
    if steps.size == 0:
        raise DetectionError(f"auto-tune: no saturated pixels in ROI {used_roi} (saturation above {s_cut:.0f})")
    ang = np.radians(steps * DEG_PER_HUE_STEP)
    pts = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    eps = 2 * math.sin(math.radians(CLUSTER_EPS_DEG) / 2)  # chord length of CLUSTER_EPS_DEG
    labels = DBSCAN(eps=eps, min_samples=min_px).fit(pts, sample_weight=counts[steps]).labels_
    clusters = [steps[labels == k] for k in sorted(set(labels.tolist()) - {-1})]
    if not clusters:
        raise DetectionError(f"auto-tune: no hue cluster of at least {min_px} saturated pixels in ROI {used_roi}")

    # circular mean and span (offsets from the mean) of each cluster
    info = []
    for c in clusters:
        w = counts[c].astype(float)
        a = np.radians(c * DEG_PER_HUE_STEP)
        mean = math.degrees(math.atan2(float(np.sum(w * np.sin(a))), float(np.sum(w * np.cos(a))))) % 360.0
        offs = [_circ_diff(h * DEG_PER_HUE_STEP, mean) for h in c]
        half = DEG_PER_HUE_STEP / 2
        info.append((mean, float((mean + min(offs) - half) % 360.0), float((mean + max(offs) + half) % 360.0), c))
    info.sort(key=lambda t: t[0])
    canonical = dict(HUE_WHEEL_DEG if canonical_hues is None else canonical_hues)
    names, canon_d, warnings = _name_clusters([t[0] for t in info], canonical)

    n = len(info)
    ranges: list[ColorRange] = []
    reports: list[ColorReport] = []
    s_all = hsv[..., 1].ravel()
    h_all = hsv[..., 0].ravel()
    for i, (mean, lo, hi, c) in enumerate(info):
        if n > 1:
            prev_hi, next_lo = info[i - 1][2], info[(i + 1) % n][1]
            gap_lo, gap_hi = (lo - prev_hi) % 360.0, (next_lo - hi) % 360.0
            m_lo, m_hi = min(margin_deg, gap_lo / 2), min(margin_deg, gap_hi / 2)
        else:
            m_lo = m_hi = margin_deg
        hmin, hmax = (lo - m_lo) % 360.0, (hi + m_hi) % 360.0
        in_cluster = sat & np.isin(h_all, c)
        s_lo = float(np.percentile(s_all[in_cluster], 1))
        smin = int(math.ceil((bg_s95 + s_lo) / 2))
        vmin = int(round(VMIN_FRACTION_OF_BACKGROUND * bg_v))
        rng = ColorRange(round(float(hmin), 2), round(float(hmax), 2), smin, 255, vmin, 255)
        ranges.append(rng)
        margin, nearest = None, None
        if n > 1:
            # distance from this range's edges to the other clusters' pixels
            cands = [((info[j][1] - rng.hmax_deg) % 360.0, j) for j in range(n) if j != i]
            cands += [((rng.hmin_deg - info[j][2]) % 360.0, j) for j in range(n) if j != i]
            margin_f, j = min(cands)
            margin = round(float(margin_f), 2)
            nearest = names[j]
        reports.append(ColorReport(names[i], rng, round(mean, 2), (round(lo, 2), round(hi, 2)), 0, margin, nearest,
                                   round(canon_d[i], 2)))

    # pixels each range holds, and the expected cube area (median top face of the colour blobs)
    areas = []
    value = hsv[..., 2]
    final = []
    for rep in reports:
        mask = color_mask(hsv, rep.range)
        final.append(ColorReport(rep.name, rep.range, rep.mean_hue_deg, rep.span_deg, int(np.count_nonzero(mask)),
                                 rep.margin_deg, rep.nearest, rep.canonical_deg))
        k, lab, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        for j in range(1, k):
            if stats[j, cv2.CC_STAT_AREA] < min_px:
                continue
            vals = value[lab == j]
            areas.append(int(np.count_nonzero(vals >= TOP_FACE_FRACTION * np.percentile(vals, 90))))
    area = float(np.median(areas)) if areas else DEFAULT_CUBE_AREA_PX
    if not areas:
        warnings.append(f"no cube-sized blob found; cube area left at {DEFAULT_CUBE_AREA_PX:.0f} px")
    base = shape if shape is not None else CubeShape()
    cube = CubeShape(area, base.area_ratio, base.max_aspect, base.min_solidity, base.top_face_fraction)
    cfg = VisionConfig(roi=used_roi, colors={r.name: r.range for r in final}, cube=cube)
    for w in warnings:
        log.warning(w)
    return cfg, AutoTuneReport(tuple(final), bg_s, bg_s95, bg_v, s_cut, area, tuple(warnings))


def hue_of_rgb(rgb: tuple[float, ...]) -> float:
    """Hue [deg] of an RGB colour with components in [0, 1] (e.g. a cell colour's ``rgba``)."""
    import colorsys

    h, _, _ = colorsys.rgb_to_hsv(float(rgb[0]), float(rgb[1]), float(rgb[2]))
    return h * 360.0


def canonical_hues(colors: Mapping[str, tuple[float, ...]] | None = None) -> dict[str, float]:
    """Names for hue clusters: :data:`HUE_WHEEL_DEG`, overridden and extended by a cell's ``colors`` (RGBA)."""
    out = dict(HUE_WHEEL_DEG)
    for name, rgba in (colors or {}).items():
        out[name] = hue_of_rgb(rgba)
    return out
