"""A URDF's drawable geometry: per link its visual shapes (collision shapes where a link has no visual), and
its joints, read with the standard library's XML parser (for drawing only; kinematics is Pinocchio's).

Every robot is drawn from its own URDF: boxes, cylinders and spheres as primitives, meshes by file.
"""

from __future__ import annotations

import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wsort.errors import ConfigError

log = logging.getLogger(__name__)

DEFAULT_RGBA = (0.6, 0.6, 0.6, 1.0)


@dataclass(frozen=True)
class Shape:
    """One drawable shape of a link.

    Attributes:
        kind: ``"box"``, ``"cylinder"`` (along its z axis), ``"sphere"`` or ``"mesh"``.
        size: box: full edge lengths (x, y, z) [m]; cylinder: (radius, length) [m]; sphere: (radius,) [m];
            mesh: scale (x, y, z).
        T_shape_to_link: The shape's origin in its link frame, shape (4, 4).
        rgba: Colour, 0-1.
        mesh: The mesh file (``None`` for a primitive).
    """

    kind: str
    size: tuple[float, ...]
    T_shape_to_link: np.ndarray
    rgba: tuple[float, float, float, float] = DEFAULT_RGBA
    mesh: Path | None = None


@dataclass(frozen=True)
class Joint:
    """A URDF joint: ``T_child_to_parent`` [m] at zero joint value, its unit ``axis`` in the child frame."""

    name: str
    kind: str
    parent: str
    child: str
    T_child_to_parent: np.ndarray
    axis: tuple[float, float, float]
    limits: tuple[float, float] = (0.0, 0.0)  # lower, upper [rad or m]


@dataclass(frozen=True)
class RobotGeometry:
    """The links' shapes (link name -> shapes, in URDF order) and the joints."""

    links: dict[str, list[Shape]] = field(default_factory=dict)
    joints: list[Joint] = field(default_factory=list)


def _floats(text: str | None, n: int, default: Sequence[float]) -> tuple[float, ...]:
    if text is None:
        return tuple(default)
    vals = tuple(float(v) for v in text.split())
    if len(vals) != n:
        raise ValueError(f"expected {n} numbers, got {text!r}")
    return vals


def _origin(el: ET.Element | None) -> np.ndarray:
    """The 4x4 transform of a URDF ``<origin xyz rpy>`` (rpy: fixed-axis roll, pitch, yaw [rad])."""
    T = np.eye(4)
    if el is None:
        return T
    x, y, z = _floats(el.get("xyz"), 3, (0, 0, 0))
    r, p, yw = _floats(el.get("rpy"), 3, (0, 0, 0))
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(yw), math.sin(yw)
    T[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                 [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                 [-sp, cp * sr, cp * cr]]
    T[:3, 3] = (x, y, z)
    return T


def _resolve_mesh(name: str, urdf: Path, package_dirs: Sequence[Path]) -> Path | None:
    """A mesh file name (``package://pkg/path``, relative to the URDF, or absolute) as an existing path."""
    cands: list[Path] = []
    if name.startswith("package://"):
        rel = name[len("package://"):]
        pkg_rel = rel.split("/", 1)[1] if "/" in rel else rel
        for d in (*package_dirs, urdf.parent):
            cands += [Path(d) / rel, Path(d) / pkg_rel]
    elif name.startswith("file://"):
        cands.append(Path(name[len("file://"):]))
    else:
        cands += [urdf.parent / name, Path(name)]
    return next((c for c in cands if c.is_file()), None)


def load_robot_geometry(urdf: str | Path, package_dirs: Sequence[Path] = ()) -> RobotGeometry:
    """Read a URDF's shapes and joints.

    Raises:
        ConfigError: The file cannot be read or parsed.
    """
    path = Path(urdf)
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ConfigError(path, None, f"cannot read the URDF ({exc})") from None
    materials: dict[str, tuple[float, float, float, float]] = {}
    for m in root.findall("material"):
        c = m.find("color")
        if m.get("name") and c is not None:
            materials[str(m.get("name"))] = _floats(c.get("rgba"), 4, DEFAULT_RGBA)  # type: ignore[assignment]
    out = RobotGeometry()
    try:
        for link in root.findall("link"):
            name = str(link.get("name"))
            elements = link.findall("visual") or link.findall("collision")
            shapes: list[Shape] = []
            for el in elements:
                shape = _shape(el, materials, path, package_dirs)
                if shape is not None:
                    shapes.append(shape)
            out.links[name] = shapes
        for j in root.findall("joint"):
            parent, child = j.find("parent"), j.find("child")
            if parent is None or child is None:
                continue
            axis_el = j.find("axis")
            axis = _floats(axis_el.get("xyz") if axis_el is not None else None, 3, (1, 0, 0))
            n = math.sqrt(sum(a * a for a in axis)) or 1.0
            lim = j.find("limit")
            limits = (float(lim.get("lower", 0)), float(lim.get("upper", 0))) if lim is not None else (0.0, 0.0)
            out.joints.append(Joint(str(j.get("name")), str(j.get("type")), str(parent.get("link")),
                                    str(child.get("link")), _origin(j.find("origin")),
                                    (axis[0] / n, axis[1] / n, axis[2] / n), limits))
    except ValueError as exc:
        raise ConfigError(path, None, f"invalid URDF geometry: {exc}") from None
    return out


def _shape(el: ET.Element, materials: dict[str, tuple[float, float, float, float]], urdf: Path,
           package_dirs: Sequence[Path]) -> Shape | None:
    geom = el.find("geometry")
    if geom is None or len(geom) == 0:
        return None
    g = geom[0]
    rgba = DEFAULT_RGBA
    mat = el.find("material")
    if mat is not None:
        c = mat.find("color")
        if c is not None:
            rgba = _floats(c.get("rgba"), 4, DEFAULT_RGBA)  # type: ignore[assignment]
        elif mat.get("name") in materials:
            rgba = materials[str(mat.get("name"))]
    T = _origin(el.find("origin"))
    if g.tag == "box":
        return Shape("box", _floats(g.get("size"), 3, (0, 0, 0)), T, rgba)
    if g.tag == "cylinder":
        return Shape("cylinder", (float(g.get("radius", 0)), float(g.get("length", 0))), T, rgba)
    if g.tag == "sphere":
        return Shape("sphere", (float(g.get("radius", 0)),), T, rgba)
    if g.tag == "mesh":
        mesh = _resolve_mesh(str(g.get("filename", "")), urdf, package_dirs)
        if mesh is None:
            log.warning("%s: mesh %s not found; not drawn", urdf, g.get("filename"))
            return None
        return Shape("mesh", _floats(g.get("scale"), 3, (1, 1, 1)), T, rgba, mesh)
    return None


def covers(shapes: Sequence[Shape], point: np.ndarray, tol: float = 0.002) -> bool:
    """Whether ``point`` [m] (link frame) is inside one of the shapes (a mesh counts as covering everything)."""
    for s in shapes:
        if s.kind == "mesh":
            return True
        local = np.linalg.solve(s.T_shape_to_link, np.append(point, 1.0))[:3]
        if s.kind == "box" and np.all(np.abs(local) <= np.asarray(s.size) / 2 + tol):
            return True
        if s.kind == "cylinder" and math.hypot(local[0], local[1]) <= s.size[0] + tol and abs(local[2]) <= s.size[1] / 2 + tol:
            return True
        if s.kind == "sphere" and float(np.linalg.norm(local)) <= s.size[0] + tol:
            return True
    return False


def thickness(shapes: Sequence[Shape], direction: np.ndarray) -> float:
    """A link's thickness across ``direction`` (unit, link frame) [m]: the smallest extent of its largest
    primitive across that direction (for connectors drawn between its joints)."""
    best, best_vol = 0.0, -1.0
    for s in shapes:
        if s.kind == "box":
            R = s.T_shape_to_link[:3, :3]
            d_local = np.abs(R.T @ direction)
            dims = np.asarray(s.size)
            across = [dims[i] for i in range(3) if d_local[i] < 0.9] or list(dims)
            vol, t = float(np.prod(dims)), float(min(across))
        elif s.kind == "cylinder":
            vol, t = math.pi * s.size[0] ** 2 * s.size[1], 2 * s.size[0]
        elif s.kind == "sphere":
            vol, t = s.size[0] ** 3 * 4.19, 2 * s.size[0]
        else:
            continue
        if vol > best_vol:
            best, best_vol = t, vol
    return best


__all__ = ["Joint", "RobotGeometry", "Shape", "covers", "load_robot_geometry", "thickness"]
