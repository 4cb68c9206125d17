"""Lighting presets of the renderer (data/lighting.yaml)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wsort.config.node import Node
from wsort.resources import data_path


@dataclass(frozen=True)
class Lighting:
    """A lighting preset for the renderer (data/lighting.yaml)."""

    name: str
    direction: tuple[float, float, float]  # towards the light, base frame
    color: tuple[float, float, float]  # RGB in [0, 1]
    ambient: float
    diffuse: float
    specular: float


def load_lighting(name: str, path: str | Path | None = None) -> Lighting:
    from wsort.errors import InputError

    path = Path(path) if path is not None else data_path("lighting.yaml")
    n = Node.load(path)
    n.version()
    presets = n.node("presets")
    if name not in presets.data:
        raise InputError(f"--lighting: unknown preset {name!r}; known: {', '.join(presets.keys())}")
    p = presets.node(name)
    d = p.vec("direction", 3)
    c = p.vec("color", 3)
    return Lighting(name, (d[0], d[1], d[2]), (c[0], c[1], c[2]), p.float("ambient", lo=0),
                    p.float("diffuse", lo=0), p.float("specular", lo=0))


def lighting_names(path: str | Path | None = None) -> list[str]:
    n = Node.load(Path(path) if path is not None else data_path("lighting.yaml"))
    return list(n.node("presets").keys())


