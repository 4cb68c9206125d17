"""Converting the course's ROS ``vision_config.yaml`` (sagittarius colour detector layout) to wsort's.

The ROS file holds one mapping per colour, ``red: {hmin: 0, hmax: 40}`` (optionally ``smin``, ``smax``,
``vmin``, ``vmax`` on 0-255), and an ``image:`` mapping with ``ROI_x``, ``ROI_y``, ``ROI_wdith`` (sic; or
``ROI_width``), ``ROI_height`` and the pixel-to-table regression ``reg_x``, ``reg_y``. Hue is on the
scale of the tool that wrote it: 180 (OpenCV 8-bit), 255 (OpenCV ``_FULL``) or 360 (degrees); it is
converted to degrees. ``hmin > hmax`` wraps through 0. The regression is not vision's business: it is
reported as left out (``wsort calibrate`` fits the pixel-to-table mapping).

Without a given scale it is inferred from the values: a hue above 180 rules out OpenCV's 8-bit scale
(0-179), and then degrees (360) are taken — the course's detector converts the image to float before
``cvtColor``, which gives degrees; give 255 for OpenCV's ``_FULL`` scale. A red range that touches 0
(``red: {hmin: 0, hmax: 40}``) misses every red pixel whose hue falls just below 360, as under cold light;
it is offered as wrapping through 0 (``hmin`` moved :data:`WRAP_EXTENSION_DEG` below 0, never into another
colour), with a note; ``wrap=False`` keeps it as it is, with a warning.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from wsort.config import Node
from wsort.errors import ConfigError
from wsort.vision.thresholds import (
    DEFAULT_SMIN,
    DEFAULT_VMIN,
    HUE_FULL_DEG,
    ColorRange,
    CubeShape,
    VisionConfig,
    check_color_range,
    check_overlaps,
)

HUE_SCALES = (180, 255, 360)
ROI_KEYS = ("ROI_x", "ROI_y", "ROI_height")
ROI_WIDTH_KEYS = ("ROI_width", "ROI_wdith")  # the course's file spells it ROI_wdith
EIGHT_BIT_HUE_MAX = 180  # OpenCV's 8-bit hue: 0-179
WRAP_EXTENSION_DEG = 20.0  # a range touching 0 is extended this far below it [deg] (red cubes reach ~345)


@dataclass(frozen=True)
class RosImport:
    """A converted ROS vision file.

    Attributes:
        config: The wsort configuration.
        ignored: Keys read but not converted, with why.
        defaulted: Notes on values wsort had to supply (e.g. missing saturation floors).
        hue_scale: The hue scale used (given or inferred).
        notes: What was inferred or changed: the scale, ranges made to wrap, ranges that do not wrap.
    """

    config: VisionConfig
    ignored: tuple[str, ...]
    defaulted: tuple[str, ...]
    hue_scale: int = 180
    notes: tuple[str, ...] = ()


def infer_hue_scale(hues: list[float]) -> tuple[int, str]:
    """The hue scale of a file's hue values, and why: 180 unless a value is above it, then degrees (360)."""
    top = max(hues) if hues else 0.0
    if top <= EIGHT_BIT_HUE_MAX:
        return 180, f"hue scale inferred: 180 (OpenCV 8-bit; every hue is <= {EIGHT_BIT_HUE_MAX}; give --hue-scale otherwise)"
    return 360, (f"hue scale inferred: 360 (degrees; a hue of {top:g} rules out OpenCV's 0-179; "
                 f"give --hue-scale 255 for OpenCV's _FULL scale)")


def _wrap_touching_zero(colors: dict[str, ColorRange], wrap: bool, notes: list[str]) -> dict[str, ColorRange]:
    """Ranges starting at 0 (or ending at 360) made to wrap through 0, unless another colour is there."""
    from wsort.vision.thresholds import color_overlap

    out = dict(colors)
    for name, rng in colors.items():
        if rng.wraps or not (rng.hmin_deg == 0.0 or rng.hmax_deg == 360.0):
            continue
        if not wrap:
            notes.append(f"warning: {name} {rng.hmin_deg:g}-{rng.hmax_deg:g} deg touches 0 but does not wrap: "
                         f"a {name} cube whose hue falls just below 360 (cold light) will be missed")
            continue
        if rng.hmin_deg == 0.0:
            cand = dataclasses.replace(rng, hmin_deg=HUE_FULL_DEG - WRAP_EXTENSION_DEG)
        else:
            cand = dataclasses.replace(rng, hmax_deg=WRAP_EXTENSION_DEG)
        clash = [o for o, r in colors.items() if o != name and color_overlap(cand, r) is not None]
        if clash:
            notes.append(f"warning: {name} touches 0 but cannot wrap without overlapping {', '.join(clash)}")
            continue
        out[name] = cand
        notes.append(f"{name}: {rng.hmin_deg:g}-{rng.hmax_deg:g} deg touches 0, made to wrap through it: "
                     f"{cand.hmin_deg:g}-{cand.hmax_deg:g} deg (hues just below 360 are {name} too; --no-wrap keeps it)")
    return out


def import_ros(path: str | Path, hue_scale: int | None = None, shape: CubeShape | None = None, *,
               wrap: bool = True) -> RosImport:
    """Read a ROS ``vision_config.yaml`` and convert it.

    Args:
        path: The ROS file.
        hue_scale: Full turn of its hue values: 180, 255 or 360; ``None``: inferred from the values.
        shape: Cube shape limits for the result (default :class:`CubeShape`).
        wrap: Make a range that touches 0 wrap through it (see the module docstring).

    Raises:
        ConfigError: The file or one of its keys is missing or out of range.
        InputError: ``hue_scale`` is not one of :data:`HUE_SCALES`.
    """
    from wsort.errors import InputError

    if hue_scale is not None and hue_scale not in HUE_SCALES:
        raise InputError(f"--hue-scale: expected one of {', '.join(map(str, HUE_SCALES))}, got {hue_scale}")
    n = Node.load(path)
    img = n.node("image")
    width_key = next((k for k in ROI_WIDTH_KEYS if img.has(k)), None)
    if width_key is None:
        raise img.error("ROI_wdith", "missing (neither ROI_width nor ROI_wdith is given)")
    roi = (img.int("ROI_x", lo=0), img.int("ROI_y", lo=0), img.int(width_key, lo=1), img.int("ROI_height", lo=1))
    ignored = [f"image.{k}: pixel-to-table regression (fit it with wsort calibrate)"
               for k in ("reg_x", "reg_y") if img.has(k)]
    defaulted: list[str] = []
    notes: list[str] = []
    if hue_scale is None:
        hues = [float(v) for name in n.keys() if name != "image" and isinstance(n.raw(name), dict)
                for k, v in n.raw(name).items() if k in ("hmin", "hmax") and isinstance(v, (int, float))]
        hue_scale, why = infer_hue_scale(hues)
        notes.append(why)
    colors: dict[str, ColorRange] = {}
    for name in n.keys():
        if name == "image":
            continue
        c = n.node(name)
        if not (c.has("hmin") and c.has("hmax")):
            ignored.append(f"{name}: not a colour (no hmin/hmax)")
            continue
        scale = 360.0 / hue_scale
        hmin, hmax = c.float("hmin", lo=0, hi=hue_scale), c.float("hmax", lo=0, hi=hue_scale)
        sv = {}
        for key, default in (("smin", DEFAULT_SMIN), ("smax", 255), ("vmin", DEFAULT_VMIN), ("vmax", 255)):
            if c.has(key):
                sv[key] = c.int(key, lo=0, hi=255)
            else:
                sv[key] = default
                defaulted.append(f"{name}.{key} = {default} (not in the ROS file)")
        rng = ColorRange(min(round(hmin * scale, 2), 360.0), min(round(hmax * scale, 2), 360.0), **sv)
        problem = check_color_range(rng)
        if problem is not None:
            raise ConfigError(path, name, problem)
        colors[name] = rng
    if not colors:
        raise ConfigError(path, None, "no colour with hmin/hmax found")
    colors = _wrap_touching_zero(colors, wrap, notes)
    pair = check_overlaps(colors)
    if pair is not None:
        raise ConfigError(path, pair[1], f"its hue range overlaps {pair[0]}'s ({pair[2]}, at hue scale {hue_scale})")
    cfg = VisionConfig(roi=roi, colors=colors, cube=shape if shape is not None else CubeShape(), source=Path(path))
    return RosImport(cfg, tuple(ignored), tuple(defaulted), hue_scale, tuple(notes))
