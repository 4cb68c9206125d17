"""Round objects in a colour mask: balls (and upright cylinders) as discs, touching or overlapping ones apart.

As in the published human-robot sorting work: the colour blob's L2 distance transform, thresholded at
:data:`SEED_SHARE` of its peak, leaves one core per ball (two touching or overlapping balls meet at a neck
whose distance is small); each core's peak is a first centre. The radius is found by ray casting from the
centre: :data:`RAYS` rays run outward until the mask ends, or until the brightness V jumps up by more than
:data:`V_JUMP` over the darkest value met so far on the ray (a sphere darkens toward its limb; a brighter
surface past it is another object, e.g. a same-coloured ball under this one). The middle 50 % of the ray
lengths (the shortest quarter is cut by occluders, the longest by neighbours) give the radius, and a circle
fitted to their end points (Kasa's least squares) the centre; the rays are cast once more from there.

A blob is a disc when most middle rays agree: their interquartile range is at most :data:`MAX_RAY_SPREAD` of
the radius (a square's rays span 1 to 1.41 half edges: about 0.17; a disc's a few per cent).

Ball or cylinder: a sphere's surface turns away from the light toward its limb, so its disc darkens from the
centre out; an upright cylinder's flat top, the disc seen from above, is as bright at its rim as at its centre:
:attr:`Disc.top_share` (rim over centre brightness) above :data:`CYLINDER_TOP_SHARE` is a cylinder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SEED_SHARE = 0.55  # distance-transform cores: pixels at least this share of the blob's peak distance
RAYS = 64  # rays cast from each centre
RAY_STEP_PX = 0.5  # [px] step along a ray
V_JUMP = 28.0  # [grey levels] a rise of V over the ray's darkest value so far: another surface begins
MIN_RAY_FRACTION = 0.35  # a V jump counts only past this share of the core's distance (texture near the centre)
MAX_RAY_SPREAD = 0.12  # interquartile range of the middle rays / radius, at most, for a disc
MIN_RADIUS_PX = 5.0  # [px] smaller discs are specks
CYLINDER_TOP_SHARE = 0.85  # a disc whose rim is at least this share as bright as its centre is flat (a cylinder)
RIM_BAND = (0.4, 0.7, 0.85)  # the centre: within 0.4 of the radius; the rim band: 0.7 to 0.85 of it


@dataclass(frozen=True)
class Disc:
    """A round object's image.

    Attributes:
        u, v: Centre [px] (blob coordinates as given to :func:`find_discs`).
        radius_px: Apparent radius [px]: the mean of the middle 50 % of the rays.
        spread: Interquartile range of the middle rays / radius (0 for a perfect disc).
        top_share: Median V of the rim band over the centre's (:data:`RIM_BAND`): a flat top is as bright at its
            rim as at its centre (about 1), a sphere darkens toward its limb (0.6-0.8 under the cell's lights).
        area_px: Mask pixels within the radius.
    """

    u: float
    v: float
    radius_px: float
    spread: float
    top_share: float
    area_px: float

    @property
    def shape(self) -> str:
        return "cylinder" if self.top_share > CYLINDER_TOP_SHARE else "ball"


def _cast(mask: np.ndarray, value: np.ndarray, cu: float, cv: float, core: float) -> np.ndarray:
    """Ray lengths [px], shape (RAYS,), from (cu, cv) to where the mask ends or V jumps up."""
    h, w = mask.shape
    angles = np.arange(RAYS) * (2 * math.pi / RAYS)
    du, dv = np.cos(angles), np.sin(angles)
    n_steps = int(2 * max(h, w) / RAY_STEP_PX) + 1
    t = np.arange(1, n_steps + 1) * RAY_STEP_PX  # (S,)
    uu = np.rint(cu + du[:, None] * t[None, :]).astype(int)  # (RAYS, S)
    vv = np.rint(cv + dv[:, None] * t[None, :]).astype(int)
    inside = (uu >= 0) & (uu < w) & (vv >= 0) & (vv < h)
    uc, vc = np.clip(uu, 0, w - 1), np.clip(vv, 0, h - 1)
    on = inside & (mask[vc, uc] > 0)
    val = value[vc, uc].astype(np.float64)
    darkest = np.minimum.accumulate(np.where(on, val, np.inf), axis=1)
    jump = (val - darkest > V_JUMP) & (t[None, :] > MIN_RAY_FRACTION * core)
    stop = ~on | jump
    first = np.where(stop.any(axis=1), stop.argmax(axis=1), n_steps - 1)
    return np.asarray(t[first] - RAY_STEP_PX / 2)


def _middle(lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the middle 50 % of the rays by length, and the sorted lengths."""
    order = np.argsort(lengths, kind="stable")
    q = len(order) // 4
    return order[q:len(order) - q], lengths[order]


def _fit_circle(points: np.ndarray) -> tuple[float, float] | None:
    """Kasa's least-squares circle centre of points (N, 2), or ``None`` when degenerate."""
    if len(points) < 3:
        return None
    A = np.column_stack([2 * points, np.ones(len(points))])
    b = np.sum(points**2, axis=1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    if not np.all(np.isfinite(sol)):
        return None
    return float(sol[0]), float(sol[1])


def measure_disc(mask: np.ndarray, value: np.ndarray, cu: float, cv: float, core: float) -> Disc | None:
    """Ray-cast the disc about a first centre (cu, cv) [px] whose core distance is ``core`` [px]; ``None`` when
    the rays do not agree on a circle."""
    angles = np.arange(RAYS) * (2 * math.pi / RAYS)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    for _ in range(2):
        lengths = _cast(mask, value, cu, cv, core)
        mid, _sorted = _middle(lengths)
        ends = np.array([cu, cv]) + dirs[mid] * lengths[mid, None]
        c = _fit_circle(ends)
        if c is None or math.hypot(c[0] - cu, c[1] - cv) > core:
            break
        cu, cv = c
    lengths = _cast(mask, value, cu, cv, core)
    mid, srt = _middle(lengths)
    radius = float(lengths[mid].mean())
    if radius < MIN_RADIUS_PX:
        return None
    q = len(srt) // 4
    spread = float(srt[3 * q] - srt[q]) / radius
    h, w = mask.shape
    r_in = int(math.ceil(radius))
    u0, u1 = max(int(cu) - r_in, 0), min(int(cu) + r_in + 1, w)
    v0, v1 = max(int(cv) - r_in, 0), min(int(cv) + r_in + 1, h)
    gu, gv = np.meshgrid(np.arange(u0, u1), np.arange(v0, v1))
    d2 = (gu - cu) ** 2 + (gv - cv) ** 2
    sub_mask = mask[v0:v1, u0:u1] > 0
    area = float(np.count_nonzero(sub_mask & (d2 <= radius**2)))
    vsub = value[v0:v1, u0:u1].astype(np.float64)
    centre = vsub[sub_mask & (d2 <= (RIM_BAND[0] * radius) ** 2)]
    rim = vsub[sub_mask & (d2 >= (RIM_BAND[1] * radius) ** 2) & (d2 <= (RIM_BAND[2] * radius) ** 2)]
    flat = float(np.median(rim) / max(float(np.median(centre)), 1.0)) if len(centre) and len(rim) else 0.0
    return Disc(float(cu), float(cv), radius, spread, flat, area)


def find_discs(mask: np.ndarray, value: np.ndarray, min_radius_px: float = MIN_RADIUS_PX) -> tuple[list[Disc], int]:
    """The discs of one colour blob.

    Args:
        mask: The blob, shape (H, W), uint8 (non-zero inside).
        value: HSV's V of the same pixels, shape (H, W), uint8.
        min_radius_px: Smallest core distance [px] that seeds a disc.

    Returns:
        The discs the rays agree on (spread at most :data:`MAX_RAY_SPREAD`), largest first; and the count of
        cores turned down (not round).
    """
    import cv2

    m = (mask > 0).astype(np.uint8)
    dt = cv2.distanceTransform(m, cv2.DIST_L2, 5)
    peak = float(dt.max()) if dt.size else 0.0
    if peak < min_radius_px:
        return [], 0
    cores = (dt >= SEED_SHARE * peak).astype(np.uint8)
    n, labels = cv2.connectedComponents(cores, connectivity=8)
    out: list[Disc] = []
    rejected = 0
    for i in range(1, n):
        sel = labels == i
        d = np.where(sel, dt, 0.0)
        k = int(np.argmax(d))
        cv, cu = divmod(k, d.shape[1])
        core = float(d.flat[k])
        if core < min_radius_px:
            continue
        disc = measure_disc(m, value, float(cu), float(cv), core)
        if disc is None or disc.spread > MAX_RAY_SPREAD:
            rejected += 1
            continue
        out.append(disc)
    out.sort(key=lambda dd: -dd.radius_px)
    return out, rejected


__all__ = ["CYLINDER_TOP_SHARE", "Disc", "MAX_RAY_SPREAD", "SEED_SHARE", "find_discs", "measure_disc"]
