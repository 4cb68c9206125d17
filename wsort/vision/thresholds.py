"""The vision configuration (``calib/vision.yaml``): region of interest, per-colour HSV ranges, cube shape.

Units, fixed for the whole package:

* hue in degrees, 0-360; a range with ``hmin_deg > hmax_deg`` wraps through 0 (red: 350 -> 10);
* saturation and value on OpenCV's 0-255 scale;
* the region of interest and areas in pixels of the full image.

The file, version 1::

    version: 1
    roi: {x: 81, y: 66, width: 478, height: 348}        # px, top-left corner and size
    colors:                                             # every colour here is detected, in this order
      red: {hmin_deg: 348.0, hmax_deg: 12.0, smin: 113, smax: 255, vmin: 41, vmax: 255}
    cube:                                               # what one cube's top face looks like
      area_px: 1024                                     # expected top-face area
      area_ratio: [0.6, 1.45]                           # accepted area / area_px of one cube
      max_aspect: 1.35                                  # longer / shorter side of the min-area rectangle
      min_solidity: 0.85                                # pixels / convex-hull area
      top_face_fraction: 0.85                           # top face: V >= this x the blob's bright level
      corner_fraction: 0.15                             # rectangle corner to blob, at most this x the edge
    morphology: {open_px: 3, close_px: 3}               # kernel sizes (0: off)
    shapes: [cube, ball, cylinder]                      # what to look for (default [cube]: a disc is no object)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from wsort.config import Node, write_yaml
from wsort.errors import ConfigError

VISION_VERSION = 1
HUE_FULL_DEG = 360.0

# defaults: the nominal capture pose's recognition area projected into the 640x480 image, widened by 1.5 cm
DEFAULT_ROI_PX = (81, 66, 478, 348)
DEFAULT_SMIN = 100  # saturation floor when nothing better is known [0-255]
DEFAULT_VMIN = 40  # value floor when nothing better is known [0-255]
DEFAULT_CUBE_AREA_PX = 1024.0  # a 2 cm top face seen from the capture pose [px]
HUE_STEP_DEG = HUE_FULL_DEG / 256  # hue resolution of detection (OpenCV's COLOR_RGB2HSV_FULL) [deg]

# the keys a vision file may hold, per section (anything else is refused: a typo would be silently ignored)
TOP_KEYS = ("version", "roi", "colors", "cube", "morphology", "shapes")
SHAPES = ("cube", "ball", "cylinder")
DEFAULT_SHAPES = ("cube",)  # a file without ``shapes``: cubes only, a round blob (a bottle cap) is rejected
ROI_KEYS = ("x", "y", "width", "height")
COLOR_KEYS = ("hmin_deg", "hmax_deg", "smin", "smax", "vmin", "vmax")
CUBE_KEYS = ("area_px", "area_ratio", "max_aspect", "min_solidity", "top_face_fraction", "corner_fraction")
MORPHOLOGY_KEYS = ("open_px", "close_px")


@dataclass(frozen=True)
class ColorRange:
    """The HSV box of one colour.

    Attributes:
        hmin_deg, hmax_deg: Hue interval [deg], 0-360; ``hmin_deg > hmax_deg`` wraps through 0.
        smin, smax: Saturation interval, 0-255.
        vmin, vmax: Value interval, 0-255.
    """

    hmin_deg: float
    hmax_deg: float
    smin: int = DEFAULT_SMIN
    smax: int = 255
    vmin: int = DEFAULT_VMIN
    vmax: int = 255

    @property
    def wraps(self) -> bool:
        """True when the hue interval runs through 0 (e.g. red, 350 -> 10)."""
        return self.hmin_deg > self.hmax_deg

    def hue_arcs(self) -> tuple[tuple[float, float], ...]:
        """The hue interval as one or two closed arcs (lo, hi) [deg] inside [0, 360]."""
        if self.wraps:
            return ((self.hmin_deg, HUE_FULL_DEG), (0.0, self.hmax_deg))
        return ((self.hmin_deg, self.hmax_deg),)

    @property
    def width_deg(self) -> float:
        """Angular width of the hue interval [deg]."""
        return (self.hmax_deg - self.hmin_deg) % HUE_FULL_DEG if self.wraps else self.hmax_deg - self.hmin_deg

    def contains_hue(self, hue_deg: float) -> bool:
        """Whether a hue [deg] lies in the interval (inclusive)."""
        h = hue_deg % HUE_FULL_DEG
        if self.wraps:
            return h >= self.hmin_deg or h <= self.hmax_deg
        return self.hmin_deg <= h <= self.hmax_deg


@dataclass(frozen=True)
class CubeShape:
    """What a cube's top face looks like in the image, and how far a blob may differ and still count.

    Attributes:
        area_px: Expected top-face area of one cube [px].
        area_ratio: Accepted (low, high) of blob area / ``area_px`` for one cube.
        max_aspect: Largest accepted long/short side ratio of the minimum-area rectangle.
        min_solidity: Smallest accepted pixel count / convex-hull area.
        top_face_fraction: A blob's pixel belongs to the top face when its V is at least this fraction of
            the blob's bright level (the side faces are darker under flat shading, whatever the lighting).
        corner_fraction: Largest accepted distance from each corner of the minimum-area rectangle to the
            blob, as a fraction of the expected edge: a square fills its corners, a disc (a bottle cap)
            leaves 0.21 of its diameter empty at each.
    """

    area_px: float = DEFAULT_CUBE_AREA_PX
    area_ratio: tuple[float, float] = (0.6, 1.45)
    max_aspect: float = 1.35
    min_solidity: float = 0.85
    top_face_fraction: float = 0.85
    corner_fraction: float = 0.15


@dataclass(frozen=True)
class VisionConfig:
    """Everything detection needs to know, read from ``calib/vision.yaml``.

    Attributes:
        roi: Region of interest (x, y, width, height) [px] in the full image.
        colors: Colour name -> HSV range, in detection order.
        cube: Expected top-face size and shape limits.
        open_px, close_px: Morphological opening and closing kernel sizes [px] (0: off).
        shapes: The shapes detection looks for (``cube``, ``ball``, ``cylinder``); without ``ball`` and
            ``cylinder`` a round blob is rejected (a bottle cap in a cube cell), with one of them only, every disc
            is of that shape.
        source: File the configuration was read from, if any.
    """

    roi: tuple[int, int, int, int]
    colors: Mapping[str, ColorRange]
    cube: CubeShape = field(default_factory=CubeShape)
    open_px: int = 3
    close_px: int = 3
    source: Path | None = None
    shapes: tuple[str, ...] = DEFAULT_SHAPES

    def with_color(self, name: str, rng: ColorRange) -> VisionConfig:
        """A copy with colour ``name`` set to ``rng`` (others kept, order kept, a new colour last)."""
        colors = dict(self.colors)
        colors[name] = rng
        return dataclasses.replace(self, colors=colors)

    def with_roi(self, roi: tuple[int, int, int, int]) -> VisionConfig:
        """A copy with another region of interest."""
        return dataclasses.replace(self, roi=roi)


def default_vision() -> VisionConfig:
    """A configuration with the default ROI and cube shape and no colours yet."""
    return VisionConfig(roi=DEFAULT_ROI_PX, colors={})


def check_color_range(rng: ColorRange) -> str | None:
    """The problem with a colour range, or ``None`` when it is valid.

    A hue interval must hold at least one of detection's hue levels (steps of :data:`HUE_STEP_DEG`):
    ``hmin_deg == hmax_deg`` is refused as empty rather than read as a full turn.
    """
    for name in ("hmin_deg", "hmax_deg"):
        v = getattr(rng, name)
        if not 0.0 <= v <= HUE_FULL_DEG:
            return f"{name} {v} is out of range [0, 360]"
    if rng.hmin_deg == rng.hmax_deg:
        return f"the hue range {rng.hmin_deg:g}-{rng.hmax_deg:g} deg is empty (hmin_deg == hmax_deg)"
    if not any(math.floor(hi / HUE_STEP_DEG) >= math.ceil(lo / HUE_STEP_DEG) for lo, hi in rng.hue_arcs()):
        return (f"the hue range {rng.hmin_deg:g}-{rng.hmax_deg:g} deg is empty: it holds no hue level "
                f"(levels are {HUE_STEP_DEG:.3f} deg apart)")
    for lo, hi in (("smin", "smax"), ("vmin", "vmax")):
        a, b = getattr(rng, lo), getattr(rng, hi)
        for n, v in ((lo, a), (hi, b)):
            if not 0 <= v <= 255:
                return f"{n} {v} is out of range [0, 255]"
        if a > b:
            return f"{lo} {a} is above {hi} {b}"
    return None


def _arcs_meet(a: ColorRange, b: ColorRange) -> tuple[float, float] | None:
    """The first hue interval [deg] two ranges share, or ``None``."""
    for a_lo, a_hi in a.hue_arcs():
        for b_lo, b_hi in b.hue_arcs():
            lo, hi = max(a_lo, b_lo), min(a_hi, b_hi)
            if lo <= hi:
                return lo, hi
    return None


def color_overlap(a: ColorRange, b: ColorRange) -> str | None:
    """How two colours' HSV boxes overlap (a pixel would be reported as both), or ``None`` when they don't.

    Boxes overlap when their hue intervals share a hue and their S and V intervals intersect too.
    """
    shared = _arcs_meet(a, b)
    if shared is None:
        return None
    s_lo, s_hi = max(a.smin, b.smin), min(a.smax, b.smax)
    v_lo, v_hi = max(a.vmin, b.vmin), min(a.vmax, b.vmax)
    if s_lo > s_hi or v_lo > v_hi:
        return None
    return f"hue {shared[0]:g}-{shared[1]:g} deg, S {s_lo}-{s_hi}, V {v_lo}-{v_hi}"


def check_overlaps(colors: Mapping[str, ColorRange]) -> tuple[str, str, str] | None:
    """The first pair of colours whose boxes overlap, as (first, second, where), or ``None``."""
    names = list(colors)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            where = color_overlap(colors[a], colors[b])
            if where is not None:
                return a, b, where
    return None


def overlap_problem(a: str, b: str, where: str) -> str:
    """How colour ``b`` overlaps colour ``a`` (``where``: the shared HSV values)."""
    return f"overlaps colors.{a} ({where}): a cube there would be reported as both; narrow one of them"


def _check_keys(node: Node, allowed: tuple[str, ...]) -> None:
    """Refuse a key that is not in ``allowed`` (naming it and the accepted keys)."""
    for key in node.keys():
        if key not in allowed:
            raise node.error(key, f"unknown key (expected one of: {', '.join(allowed)})")


def _duplicate_colors(path: str | Path) -> None:
    """Refuse a colour given twice under ``colors:`` (YAML would keep the last one without a word).

    The file is composed (parsed into nodes, nothing constructed) with PyYAML's SafeLoader; names are
    compared case-insensitively, since ``Red`` and ``red`` would be one colour to a person.
    """
    import yaml

    text = Path(path).read_text(encoding="utf-8")
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    if not isinstance(root, yaml.MappingNode):
        return
    for key, value in root.value:
        if key.value != "colors" or not isinstance(value, yaml.MappingNode):
            continue
        seen: dict[str, tuple[str, int]] = {}
        for k, _ in value.value:
            name = str(k.value)
            line = k.start_mark.line + 1
            if name.strip().lower() in seen:
                first, first_line = seen[name.strip().lower()]
                raise ConfigError(path, f"colors.{name}",
                                  f"duplicate colour (line {line}; {first!r} is already defined on line {first_line})")
            seen[name.strip().lower()] = (name, line)


def load_vision(path: str | Path) -> VisionConfig:
    """Read and validate a vision file.

    Raises:
        ConfigError: The file is missing or invalid; the message names the file and the key.
    """
    n = Node.load(path)
    n.version(VISION_VERSION)
    _check_keys(n, TOP_KEYS)
    _duplicate_colors(path)
    r = n.node("roi")
    _check_keys(r, ROI_KEYS)
    roi = (r.int("x", lo=0), r.int("y", lo=0), r.int("width", lo=1), r.int("height", lo=1))
    cn = n.node("colors")
    colors: dict[str, ColorRange] = {}
    for name in cn.keys():
        c = cn.node(name)
        _check_keys(c, COLOR_KEYS)
        rng = ColorRange(
            hmin_deg=c.float("hmin_deg", lo=0, hi=HUE_FULL_DEG), hmax_deg=c.float("hmax_deg", lo=0, hi=HUE_FULL_DEG),
            smin=c.int("smin", lo=0, hi=255), smax=c.int("smax", lo=0, hi=255),
            vmin=c.int("vmin", lo=0, hi=255), vmax=c.int("vmax", lo=0, hi=255))
        problem = check_color_range(rng)
        if problem is not None:
            raise c.error(None, problem)
        colors[name] = rng
    if not colors:
        raise cn.error(None, "no colours defined (add one with `wsort tune-hsv --color NAME ...` or --auto)")
    pair = check_overlaps(colors)
    if pair is not None:
        raise cn.error(pair[1], overlap_problem(*pair))
    cube = CubeShape()
    if n.has("cube"):
        cb = n.node("cube")
        _check_keys(cb, CUBE_KEYS)
        area_ratio = cb.interval("area_ratio") if cb.has("area_ratio") else cube.area_ratio
        if area_ratio[0] <= 0:
            raise cb.error("area_ratio", f"expected a positive low bound, got {area_ratio[0]}")
        cube = CubeShape(
            area_px=cb.float("area_px", cube.area_px, lo=4.0), area_ratio=area_ratio,
            max_aspect=cb.float("max_aspect", cube.max_aspect, lo=1.0),
            min_solidity=cb.float("min_solidity", cube.min_solidity, lo=0.0, hi=1.0),
            top_face_fraction=cb.float("top_face_fraction", cube.top_face_fraction, lo=0.05, hi=1.0),
            corner_fraction=cb.float("corner_fraction", cube.corner_fraction, lo=0.0, hi=1.0))
    open_px, close_px = 3, 3
    if n.has("morphology"):
        m = n.node("morphology")
        _check_keys(m, MORPHOLOGY_KEYS)
        open_px, close_px = m.int("open_px", 3, lo=0, hi=31), m.int("close_px", 3, lo=0, hi=31)
    shapes = n.strs("shapes", list(DEFAULT_SHAPES))
    for shape in shapes:
        if shape not in SHAPES:
            raise n.error("shapes", f"{shape!r} is not one of: {', '.join(SHAPES)}")
    return VisionConfig(roi=roi, colors=colors, cube=cube, open_px=open_px, close_px=close_px, source=Path(path),
                        shapes=tuple(dict.fromkeys(shapes)))


def vision_to_dict(cfg: VisionConfig) -> dict[str, object]:
    """The YAML layout of a configuration (see the module docstring)."""
    x, y, w, h = cfg.roi
    return {
        "version": VISION_VERSION,
        "roi": {"x": int(x), "y": int(y), "width": int(w), "height": int(h)},
        "colors": {name: {"hmin_deg": round(float(c.hmin_deg), 2), "hmax_deg": round(float(c.hmax_deg), 2),
                          "smin": int(c.smin), "smax": int(c.smax), "vmin": int(c.vmin), "vmax": int(c.vmax)}
                   for name, c in cfg.colors.items()},
        "cube": {"area_px": round(float(cfg.cube.area_px), 1), "area_ratio": [float(v) for v in cfg.cube.area_ratio],
                 "max_aspect": float(cfg.cube.max_aspect), "min_solidity": float(cfg.cube.min_solidity),
                 "top_face_fraction": float(cfg.cube.top_face_fraction),
                 "corner_fraction": float(cfg.cube.corner_fraction)},
        "morphology": {"open_px": int(cfg.open_px), "close_px": int(cfg.close_px)},
        **({} if tuple(cfg.shapes) == DEFAULT_SHAPES else {"shapes": list(cfg.shapes)}),
    }


def save_vision(cfg: VisionConfig, path: str | Path, header: str = "") -> Path:
    """Write a configuration atomically (an existing file is never left half-written).

    Raises:
        ConfigError: A colour range is invalid or empty, or two colours overlap (nothing is written; see
            :mod:`wsort.vision.consistency`).
        InputError: The folder does not exist or cannot be written.
    """
    from wsort.vision.consistency import vision_problem

    found = vision_problem(cfg)
    if found is not None:
        raise ConfigError(path, *found)
    head = header or "wsort vision configuration: HSV thresholds per colour (hue deg 0-360, S/V 0-255), ROI px"
    return write_yaml(path, vision_to_dict(cfg), header=head)
