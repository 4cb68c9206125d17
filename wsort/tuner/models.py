"""The JSON the page sends, as typed models: anything else is refused with a 422 before any code runs.

Bounds are the vision file's own (hue 0-360 deg, S and V 0-255, a positive ROI); a contradiction between
colours (an empty range, an overlap) is not a malformed request: it is analysed and shown, and refused by
the save, with the line ``wsort tune-hsv`` prints.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, field_validator

from wsort.vision import ColorRange, CubeShape, VisionConfig

__all__ = ["AnalyzeRequest", "AutoRequest", "ColorIn", "ConfigIn", "CubeIn", "SampleRequest", "SaveRequest",
           "config_out"]

MAX_COLORS = 24  # colours in one configuration
NAME_PATTERN = r"^[A-Za-z][A-Za-z0-9_-]{0,31}$"  # a colour name: a YAML key and an HTML id, no escaping needed
MAX_IMAGE_SIDE_PX = 1 << 15  # larger than any camera image [px]

Hue = Annotated[float, Field(ge=0.0, le=360.0)]
Level = Annotated[int, Field(ge=0, le=255)]
Px = Annotated[int, Field(ge=0, le=MAX_IMAGE_SIDE_PX)]
Side = Annotated[int, Field(ge=1, le=MAX_IMAGE_SIDE_PX)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


class ColorIn(_Strict):
    """One colour's HSV box (hue [deg], S and V 0-255)."""

    name: Annotated[str, Field(pattern=NAME_PATTERN)]
    hmin_deg: Hue
    hmax_deg: Hue
    smin: Level
    smax: Level
    vmin: Level
    vmax: Level


class CubeIn(_Strict):
    """The cube's expected top face (see :class:`wsort.vision.CubeShape`)."""

    area_px: Annotated[float, Field(ge=4.0, le=float(MAX_IMAGE_SIDE_PX) ** 2)]
    area_ratio: tuple[Annotated[float, Field(gt=0.0, le=100.0)], Annotated[float, Field(gt=0.0, le=100.0)]]
    max_aspect: Annotated[float, Field(ge=1.0, le=100.0)]
    min_solidity: Annotated[float, Field(ge=0.0, le=1.0)]
    top_face_fraction: Annotated[float, Field(ge=0.05, le=1.0)]


class ConfigIn(_Strict):
    """A whole configuration as the page holds it."""

    roi: tuple[Px, Px, Side, Side]
    colors: Annotated[list[ColorIn], Field(max_length=MAX_COLORS)]
    cube: CubeIn
    open_px: Annotated[int, Field(ge=0, le=31)]
    close_px: Annotated[int, Field(ge=0, le=31)]

    @field_validator("colors")
    @classmethod
    def _unique_names(cls, colors: list[ColorIn]) -> list[ColorIn]:
        seen: set[str] = set()
        for c in colors:
            if c.name in seen:
                raise ValueError(f"colour {c.name!r} is given twice")
            seen.add(c.name)
        return colors

    def to_vision(self) -> VisionConfig:
        """The :class:`VisionConfig` this describes."""
        colors = {c.name: ColorRange(c.hmin_deg, c.hmax_deg, c.smin, c.smax, c.vmin, c.vmax) for c in self.colors}
        cb = self.cube
        cube = CubeShape(cb.area_px, (cb.area_ratio[0], cb.area_ratio[1]), cb.max_aspect, cb.min_solidity,
                         cb.top_face_fraction)
        return VisionConfig(roi=self.roi, colors=colors, cube=cube, open_px=self.open_px, close_px=self.close_px)


def config_out(cfg: VisionConfig) -> dict[str, object]:
    """A configuration as the page holds it (the layout :class:`ConfigIn` reads)."""
    c = cfg.cube
    return {
        "roi": [int(v) for v in cfg.roi],
        "colors": [{"name": n, "hmin_deg": float(r.hmin_deg), "hmax_deg": float(r.hmax_deg), "smin": int(r.smin),
                    "smax": int(r.smax), "vmin": int(r.vmin), "vmax": int(r.vmax)} for n, r in cfg.colors.items()],
        "cube": {"area_px": float(c.area_px), "area_ratio": [float(v) for v in c.area_ratio],
                 "max_aspect": float(c.max_aspect), "min_solidity": float(c.min_solidity),
                 "top_face_fraction": float(c.top_face_fraction)},
        "open_px": int(cfg.open_px),
        "close_px": int(cfg.close_px),
    }


class AnalyzeRequest(_Strict):
    """Analyse the newest frame with ``config``; ``have_seq`` is the frame the page shows (-1: none)."""

    config: ConfigIn
    have_seq: Annotated[int, Field(ge=-1)] = -1
    shown: Annotated[list[Annotated[str, Field(pattern=NAME_PATTERN)]] | None, Field(max_length=MAX_COLORS)] = None


class SampleRequest(_Strict):
    """Start (or re-tune) a colour from pixel (x, y); ``name`` chooses the colour, else one is chosen."""

    config: ConfigIn
    x: Px
    y: Px
    name: Annotated[str, Field(pattern=NAME_PATTERN)] | None = None


class AutoRequest(_Strict):
    """Run the automatic tuner in ``config``'s ROI, its cube shape kept, with this hue margin [deg]."""

    config: ConfigIn
    margin_deg: Annotated[float, Field(ge=0.0, le=60.0)] = 12.0


class SaveRequest(_Strict):
    """Write ``config`` to the server's ``--out`` file (the page never names a path)."""

    config: ConfigIn
