"""Hue arithmetic of the vision stage: circular means and differences, hue clusters, names for hues.

A hue is an angle [deg, 0-360); OpenCV's 8-bit hue steps are :data:`~wsort.vision.masks.DEG_PER_HUE_STEP`
wide. Colours are named by the nearest canonical hue: :data:`HUE_WHEEL_DEG`, overridden and extended by a
cell's own colours (:func:`canonical_hues`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wsort.vision.masks import DEG_PER_HUE_STEP, HUE_STEPS

# canonical hues [deg] used to name clusters (a cell's own colours take precedence, see auto_tune)
HUE_WHEEL_DEG: dict[str, float] = {"red": 0.0, "orange": 30.0, "yellow": 60.0, "green": 120.0, "cyan": 180.0,
                                   "blue": 240.0, "magenta": 300.0}
CLUSTER_EPS_DEG = 6.0  # hue steps closer than this chain into one cluster [deg]


def circ_diff(a: float, b: float) -> float:
    """Signed smallest angle a - b [deg], in (-180, 180]."""
    d = (a - b) % 360.0
    return d - 360.0 if d > 180.0 else d


def circ_mean(hues_deg: np.ndarray, weights: np.ndarray | None = None) -> float:
    a = np.radians(hues_deg)
    w = np.ones_like(a) if weights is None else weights
    return math.degrees(math.atan2(float(np.sum(w * np.sin(a))), float(np.sum(w * np.cos(a))))) % 360.0


def name_clusters(means: list[float], canonical: Mapping[str, float]) -> tuple[list[str], list[float], list[str]]:
    names, dists, warnings = [], [], []
    for m in means:
        name, d = min(((n, abs(circ_diff(m, h))) for n, h in canonical.items()), key=lambda t: t[1])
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


@dataclass(frozen=True)
class HueCluster:
    steps: np.ndarray  # hue steps (0-255) of the cluster
    mean_deg: float
    pixels: int


def hue_clusters(hue_steps: np.ndarray, min_px: int) -> list[HueCluster]:
    from sklearn.cluster import DBSCAN

    counts = np.bincount(hue_steps, minlength=HUE_STEPS)
    steps = np.nonzero(counts)[0]
    if steps.size == 0:
        return []
    ang = np.radians(steps * DEG_PER_HUE_STEP)
    pts = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    eps = 2 * math.sin(math.radians(CLUSTER_EPS_DEG) / 2)  # chord length of CLUSTER_EPS_DEG
    labels = DBSCAN(eps=eps, min_samples=min_px).fit(pts, sample_weight=counts[steps]).labels_
    out = []
    for k in sorted(set(labels.tolist()) - {-1}):
        c = steps[labels == k]
        out.append(HueCluster(c, circ_mean(c * DEG_PER_HUE_STEP, counts[c].astype(float)), int(counts[c].sum())))
    return out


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
