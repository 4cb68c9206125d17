"""Sizes in metres and heights of detections, through the calibration's camera pose.

A detection's apparent size (a cube's top-face edge, a disc's radius [px]) is turned into metres by the camera
pose the calibration implies (:class:`wsort.calibration.camera_pose.CameraPose`): as if the object rested on
the table (``size_m``, what tells a 2 cm cube from a 4 cm one). Given the cell's object kinds, the kind of that
shape nearest in size fixes the true size (a disc whose reported shape no kind fits at a plausible height, while
a kind of the other round shape does, takes that shape), and the apparent size then says how far the object is from the
camera: ``height_m``, its top's height above the table, and ``table_xy`` on its own centre's ray at that height
(a ball resting on others is off the calibration plane). Nothing here reads the simulator.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from wsort.vision.detect import Detection

if TYPE_CHECKING:
    from wsort.calibration.camera_pose import CameraPose
    from wsort.config.objects import ObjectKind

ROUND = ("ball", "cylinder")
SIZE_TOLERANCE = 0.3  # a round object may look this share of its size smaller than on the table (image noise)
MAX_LAYERS = 4.0  # a round object's top is at most this many of its heights above the table (a pile)
STACKED_SHARE = 0.5  # a cube whose top is this share of its edge above resting on the table lies on something


def _near_kind(kinds: Mapping[str, ObjectKind], shape: str, size_m: float) -> ObjectKind | None:
    of_shape = [k for k in kinds.values() if k.shape == shape]
    return min(of_shape, key=lambda k: abs(k.size - size_m)) if of_shape else None


def _resting_face(pose: CameraPose, uv: tuple[float, float], edge_px: float) -> float:
    """The edge [m] of a horizontal square face whose height equals its edge (a cube resting on the table),
    seen ``edge_px`` [px] wide at ``uv``: the face height is linear in the assumed edge, ``z = C_z - k e``."""
    cz = float(pose.C_base[2])
    k = cz - pose.face_depth(uv, edge_px, 1.0)
    return cz / (1.0 + k)


def _fits(pose: CameraPose, d: Detection, kind: ObjectKind) -> bool:
    """Whether a round object of ``kind`` can look as large as ``d`` does: not smaller than resting on the table
    (less :data:`SIZE_TOLERANCE`), not so large it would be more than :data:`MAX_LAYERS` of its heights high."""
    uv = (d.u, d.v)
    if kind.shape == "ball":
        zc = pose.sphere_height(uv, d.size_px, kind.radius)
        return zc >= kind.radius - SIZE_TOLERANCE * kind.size and zc + kind.radius <= MAX_LAYERS * kind.height
    top = pose.face_depth(uv, 2 * d.size_px, kind.size)
    return kind.height - SIZE_TOLERANCE * kind.size <= top <= MAX_LAYERS * kind.height


def _round_shape(d: Detection, pose: CameraPose, kinds: Mapping[str, ObjectKind]) -> Detection:
    """A disc's shape, checked against the cell's round kinds: the image tells a ball from an upright cylinder
    only by how its brightness falls toward the rim (:mod:`wsort.vision.discs`), a weak cue; when no kind of the
    shape it reports can look as large as it does and a kind of the other round shape can, it is that one."""
    mine = [k for k in kinds.values() if k.shape == d.shape]
    if any(_fits(pose, d, k) for k in mine):
        return d
    other = "cylinder" if d.shape == "ball" else "ball"
    if any(_fits(pose, d, k) for k in kinds.values() if k.shape == other):
        return dataclasses.replace(d, shape=other)
    return d


def measure(dets: Sequence[Detection], pose: CameraPose, kinds: Mapping[str, ObjectKind] | None = None
            ) -> list[Detection]:
    """``dets`` with ``size_m`` and, given the cell's ``kinds``, ``height_m`` (and a ball's or cylinder's
    ``table_xy`` at its own height; a cube keeps the calibration's, exact for a cube on the table)."""
    out = []
    for d in dets:
        if kinds and d.shape in ROUND:
            d = _round_shape(d, pose, kinds)
        uv = (d.u, d.v)
        if d.shape == "ball":
            size_m = 2 * pose.resting_sphere_radius(uv, d.size_px)
        elif d.shape == "cylinder":
            size_m = _resting_face(pose, uv, 2 * d.size_px)  # (its top taken as high as it is wide)
        else:
            size_m = _resting_face(pose, uv, d.size_px)
        new = dataclasses.replace(d, size_m=float(size_m))
        kind = _near_kind(kinds, d.shape, size_m) if kinds else None
        if kind is not None:
            if d.shape == "ball":
                zc = max(pose.sphere_height(uv, d.size_px, kind.radius), kind.radius)
                xy = pose.at_height(np.array([uv]), zc)[0]
                new = dataclasses.replace(new, height_m=float(zc + kind.radius), table_xy=(float(xy[0]), float(xy[1])))
            elif d.shape == "cylinder":
                top = max(pose.face_depth(uv, 2 * d.size_px, kind.size), kind.height)
                xy = pose.at_height(np.array([uv]), top)[0]
                new = dataclasses.replace(new, height_m=float(top), table_xy=(float(xy[0]), float(xy[1])))
            else:
                top = max(pose.face_depth(uv, d.size_px, kind.size), kind.height)
                new = dataclasses.replace(new, height_m=float(top))
        out.append(new)
    return out


def cube_on_another(d: Detection, kind: ObjectKind) -> bool:
    """Whether a cube's measured top is well above a cube's resting on the table (:data:`STACKED_SHARE`)."""
    return d.height_m is not None and d.height_m > kind.height * (1 + STACKED_SHARE)


__all__ = ["STACKED_SHARE", "cube_on_another", "measure"]
