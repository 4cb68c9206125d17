"""Converting the course's ROS ``vision_config.yaml`` (sagittarius colour detector layout) to wsort's.

The ROS file holds one mapping per colour, ``red: {hmin: 0, hmax: 40}`` (optionally ``smin``, ``smax``,
``vmin``, ``vmax`` on 0-255), and an ``image:`` mapping with ``ROI_x``, ``ROI_y``, ``ROI_wdith`` (sic; or
``ROI_width``), ``ROI_height`` and the pixel-to-table regression ``reg_x``, ``reg_y``. Hue is on the
scale of the tool that wrote it: 180 (OpenCV 8-bit), 255 (OpenCV ``_FULL``) or 360 (degrees); it is
converted to degrees. ``hmin > hmax`` wraps through 0. The regression is not vision's business: it is
reported as left out (``wsort calibrate`` fits the pixel-to-table mapping).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wsort.config import Node
from wsort.errors import ConfigError
from wsort.vision.thresholds import (
    DEFAULT_SMIN,
    DEFAULT_VMIN,
    ColorRange,
    CubeShape,
    VisionConfig,
    check_color_range,
)

HUE_SCALES = (180, 255, 360)
ROI_KEYS = ("ROI_x", "ROI_y", "ROI_height")
ROI_WIDTH_KEYS = ("ROI_width", "ROI_wdith")  # the course's file spells it ROI_wdith


@dataclass(frozen=True)
class RosImport:
    """A converted ROS vision file.

    Attributes:
        config: The wsort configuration.
        ignored: Keys read but not converted, with why.
        defaulted: Notes on values wsort had to supply (e.g. missing saturation floors).
    """

    config: VisionConfig
    ignored: tuple[str, ...]
    defaulted: tuple[str, ...]


def import_ros(path: str | Path, hue_scale: int, shape: CubeShape | None = None) -> RosImport:
    """Read a ROS ``vision_config.yaml`` and convert it.

    Args:
        path: The ROS file.
        hue_scale: Full turn of its hue values: 180, 255 or 360.
        shape: Cube shape limits for the result (default :class:`CubeShape`).

    Raises:
        ConfigError: The file or one of its keys is missing or out of range.
        InputError: ``hue_scale`` is not one of :data:`HUE_SCALES`.
    """
    from wsort.errors import InputError

    if hue_scale not in HUE_SCALES:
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
    cfg = VisionConfig(roi=roi, colors=colors, cube=shape if shape is not None else CubeShape(), source=Path(path))
    return RosImport(cfg, tuple(ignored), tuple(defaulted))
