"""Lighting presets of the renderer (data/lighting.yaml)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pydantic import Field, model_validator

from wsort.config.fields import Name, NonNegative, Rgb, Vector3, Version1
from wsort.config.validate import FileModel, KeyProblem, load_model
from wsort.errors import UnknownNameError
from wsort.resources import data_path

LIGHTING_FILE_VERSION = 1


@dataclass(frozen=True)
class Lighting:
    """A lighting preset for the renderer (data/lighting.yaml)."""

    name: str
    direction: tuple[float, float, float]  # towards the light, base frame
    color: tuple[float, float, float]  # RGB in [0, 1]
    ambient: float
    diffuse: float
    specular: float


class _Preset(FileModel):
    """One preset: the direction towards the light (base frame), its colour (RGB in [0, 1]) and the ambient,
    diffuse and specular coefficients (>= 0)."""

    direction: Vector3
    color: Rgb
    ambient: NonNegative
    diffuse: NonNegative
    specular: NonNegative

    @model_validator(mode="after")
    def _has_direction(self) -> _Preset:
        if not any(self.direction):
            raise KeyProblem("direction", "expected a direction, got [0, 0, 0]")
        return self


class LightingFile(FileModel):
    """The contents of a lighting.yaml (version 1): the presets by name."""

    version: Version1 = LIGHTING_FILE_VERSION
    presets: dict[Name, _Preset] = Field(min_length=1)


def _load(path: str | Path | None) -> tuple[Path, LightingFile]:
    p = Path(path) if path is not None else data_path("lighting.yaml")
    return p, load_model(p, LightingFile)


def load_lighting(name: str, path: str | Path | None = None) -> Lighting:
    """The preset ``name`` of a lighting file (default: data/lighting.yaml).

    Raises:
        ConfigError: The file is missing or invalid.
        UnknownNameError: The file has no preset ``name`` (the message lists the file's presets).
    """
    p, f = _load(path)
    if name not in f.presets:
        raise UnknownNameError("lighting", name, list(f.presets), p, what="lighting preset")
    pr = f.presets[name]
    d, c = pr.direction, pr.color
    return Lighting(name, (d[0], d[1], d[2]), (c[0], c[1], c[2]), pr.ambient, pr.diffuse, pr.specular)


def lighting_names(path: str | Path | None = None) -> list[str]:
    """The preset names of a lighting file (default: data/lighting.yaml), in the file's order.

    Raises:
        ConfigError: The file is missing or invalid.
    """
    return list(_load(path)[1].presets)


__all__ = ["Lighting", "LightingFile", "lighting_names", "load_lighting"]
