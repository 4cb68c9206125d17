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
    morphology: {open_px: 3, close_px: 3}               # kernel sizes (0: off)
"""

from __future__ import annotations

import dataclasses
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
    """

    area_px: float = DEFAULT_CUBE_AREA_PX
    area_ratio: tuple[float, float] = (0.6, 1.45)
    max_aspect: float = 1.35
    min_solidity: float = 0.85
    top_face_fraction: float = 0.85


@dataclass(frozen=True)
class VisionConfig:
    """Everything detection needs to know, read from ``calib/vision.yaml``.

    Attributes:
        roi: Region of interest (x, y, width, height) [px] in the full image.
        colors: Colour name -> HSV range, in detection order.
        cube: Expected top-face size and shape limits.
        open_px, close_px: Morphological opening and closing kernel sizes [px] (0: off).
        source: File the configuration was read from, if any.
    """

    roi: tuple[int, int, int, int]
    colors: Mapping[str, ColorRange]
    cube: CubeShape = field(default_factory=CubeShape)
    open_px: int = 3
    close_px: int = 3
    source: Path | None = None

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
    """The problem with a colour range, or ``None`` when it is valid."""
    for name in ("hmin_deg", "hmax_deg"):
        v = getattr(rng, name)
        if not 0.0 <= v <= HUE_FULL_DEG:
            return f"{name} {v} is out of range [0, 360]"
    for lo, hi in (("smin", "smax"), ("vmin", "vmax")):
        a, b = getattr(rng, lo), getattr(rng, hi)
        for n, v in ((lo, a), (hi, b)):
            if not 0 <= v <= 255:
                return f"{n} {v} is out of range [0, 255]"
        if a > b:
            return f"{lo} {a} is above {hi} {b}"
    return None


def load_vision(path: str | Path) -> VisionConfig:
    """Read and validate a vision file.

    Raises:
        ConfigError: The file is missing or invalid; the message names the file and the key.
    """
    n = Node.load(path)
    n.version(VISION_VERSION)
    r = n.node("roi")
    roi = (r.int("x", lo=0), r.int("y", lo=0), r.int("width", lo=1), r.int("height", lo=1))
    cn = n.node("colors")
    colors: dict[str, ColorRange] = {}
    for name in cn.keys():
        c = cn.node(name)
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
    cube = CubeShape()
    if n.has("cube"):
        cb = n.node("cube")
        area_ratio = cb.interval("area_ratio") if cb.has("area_ratio") else cube.area_ratio
        if area_ratio[0] <= 0:
            raise cb.error("area_ratio", f"expected a positive low bound, got {area_ratio[0]}")
        cube = CubeShape(
            area_px=cb.float("area_px", cube.area_px, lo=4.0), area_ratio=area_ratio,
            max_aspect=cb.float("max_aspect", cube.max_aspect, lo=1.0),
            min_solidity=cb.float("min_solidity", cube.min_solidity, lo=0.0, hi=1.0),
            top_face_fraction=cb.float("top_face_fraction", cube.top_face_fraction, lo=0.05, hi=1.0))
    open_px, close_px = 3, 3
    if n.has("morphology"):
        m = n.node("morphology")
        open_px, close_px = m.int("open_px", 3, lo=0, hi=31), m.int("close_px", 3, lo=0, hi=31)
    return VisionConfig(roi=roi, colors=colors, cube=cube, open_px=open_px, close_px=close_px, source=Path(path))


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
                 "top_face_fraction": float(cfg.cube.top_face_fraction)},
        "morphology": {"open_px": int(cfg.open_px), "close_px": int(cfg.close_px)},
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
