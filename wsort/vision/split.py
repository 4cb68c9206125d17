"""Splitting one blob made of ``k`` touching top faces of equal squares into one pixel set per square.

Two same-colour cubes that touch render as one blob, and when their faces are aligned the union is a
plain 2:1 rectangle: its distance transform has a flat ridge, not two peaks, so peak-seeded watershed
cannot split it reliably. Instead the blob is modelled as ``k`` equal squares:

1. k-means on the pixel coordinates (deterministic farthest-point start) gives a first partition;
2. each part gives a square: its centroid ``c`` and edge orientation ``theta`` from the fourth-order
   circular moment ``M4 = sum((z - c)^4)`` (``z = u + i v``), whose argument is ``4 theta + pi`` for
   a square (second moments of a square are isotropic and carry no angle);
3. every pixel goes to the square of smallest Chebyshev distance in that square's own frame,
   ``max(|x'|, |y'|)``. For non-overlapping equal squares the partition is then exact: a pixel inside
   square A is at most half an edge from A's centre and more than that from any other square's.

Steps 2-3 repeat until no pixel changes side.
"""

from __future__ import annotations

import math

import numpy as np

KMEANS_ITERATIONS = 12
SQUARE_ITERATIONS = 12


def square_angle(points: np.ndarray) -> float:
    """Edge orientation [rad] in [0, pi/2) of a square pixel set, shape (N, 2), from its fourth moment."""
    d = points - points.mean(axis=0)
    z = d[:, 0] + 1j * d[:, 1]
    m4 = np.sum(z**4)
    return float(((np.angle(m4) + math.pi) / 4) % (math.pi / 2))


def _farthest_point_start(points: np.ndarray, k: int) -> np.ndarray:
    c0 = points.mean(axis=0)
    chosen = [points[int(np.argmax(np.sum((points - c0) ** 2, axis=1)))]]
    d2 = np.sum((points - chosen[0]) ** 2, axis=1)
    for _ in range(1, k):
        nxt = points[int(np.argmax(d2))]
        chosen.append(nxt)
        d2 = np.minimum(d2, np.sum((points - nxt) ** 2, axis=1))
    return np.array(chosen, dtype=float)


def _kmeans(points: np.ndarray, k: int) -> np.ndarray:
    centres = _farthest_point_start(points, k)
    labels = np.zeros(len(points), dtype=int)
    for _ in range(KMEANS_ITERATIONS):
        d2 = np.sum((points[:, None, :] - centres[None, :, :]) ** 2, axis=2)
        new = np.argmin(d2, axis=1)
        if np.array_equal(new, labels) and _ > 0:
            break
        labels = new
        centres = np.array([points[labels == j].mean(axis=0) if np.any(labels == j) else centres[j]
                            for j in range(k)])
    return labels


def split_squares(points: np.ndarray, k: int) -> np.ndarray:
    """Partition the pixels of ``k`` touching equal squares.

    Args:
        points: Pixel coordinates (u, v), shape (N, 2).
        k: Number of squares, at least 1.

    Returns:
        Labels 0..k-1 of the pixels, shape (N,).
    """
    pts = np.asarray(points, dtype=float)
    if k <= 1 or len(pts) < 2 * k:
        return np.zeros(len(pts), dtype=int)
    labels = _kmeans(pts, k)
    for _ in range(SQUARE_ITERATIONS):
        dist = np.full((len(pts), k), np.inf)
        for j in range(k):
            part = pts[labels == j]
            if len(part) < 4:
                continue
            c = part.mean(axis=0)
            th = square_angle(part)
            d = pts - c
            cs, sn = math.cos(th), math.sin(th)
            dist[:, j] = np.maximum(np.abs(d[:, 0] * cs + d[:, 1] * sn), np.abs(-d[:, 0] * sn + d[:, 1] * cs))
        new = np.argmin(dist, axis=1)
        if np.array_equal(new, labels):
            break
        labels = new
    return labels
