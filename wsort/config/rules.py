"""rules.yaml: the sorting rule, (colour, shape) -> place target, taught by a demonstration or written by hand.

The published human-robot sorting task has an operator show, once per colour, where objects of that colour go;
``wsort teach`` writes what it learned here, and ``wsort sort --rules FILE`` sorts by it instead of the cell's
pads. A rule names a colour of the cell and a shape (``cube``, ``ball``, ``cylinder``, or ``any``); the most
specific rule wins (:meth:`Rules.target_for`). Positions are in the cell frame [m]::

    version: 1
    rules:
      - color: red
        shape: any
        place: {center: [0.12, -0.245], size: [0.19, 0.125]}   # the container's extent along x, y [m]
        learned:                                                # optional: how and when
          how: demonstration
          when: "2026-12-19T18:30:00+00:00"
          drop: [0.118, -0.241]                                 # where the demonstrator released it [m]
          frames: 41                                            # scene-camera frames that saw it
          source: "wsort teach --scenario teach --seed 3"
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import model_validator

from wsort.config.cell import Box2D
from wsort.config.fields import Name, PositiveInteger, Size2, Text, Vector2, Version1
from wsort.config.io import write_yaml
from wsort.config.validate import FileModel, KeyProblem, load_model

SHAPES = ("cube", "ball", "cylinder")
"""The object shapes a rule (and a detection) can name; a rule may also say ``any``."""
Shape = Literal["cube", "ball", "cylinder"]
RuleShape = Literal["cube", "ball", "cylinder", "any"]


@dataclass(frozen=True)
class Learned:
    """How a rule came to be (for people; nothing decides on it).

    Attributes:
        how: ``demonstration`` (``wsort teach``) or ``manual``.
        when: ISO 8601 time it was learned or written.
        drop_xy: Where the demonstrator released the object, cell frame [m] (``None``: not a demonstration).
        frames: Scene-camera frames that saw the object during the demonstration (0: not a demonstration).
        source: The command or person that made it.
    """

    how: str
    when: str = ""
    drop_xy: tuple[float, float] | None = None
    frames: int = 0
    source: str = ""


@dataclass(frozen=True)
class Rule:
    """Objects of ``color`` and ``shape`` go to ``place`` (a box in the cell frame [m])."""

    color: str
    shape: str  # one of SHAPES or "any"
    place: Box2D
    learned: Learned | None = None

    def matches(self, color: str, shape: str) -> bool:
        return self.color == color and self.shape in (shape, "any")


@dataclass(frozen=True)
class Rules:
    """The sorting rule: a list of :class:`Rule`, at most one per (colour, shape)."""

    rules: tuple[Rule, ...]

    def target_for(self, color: str, shape: str = "cube") -> Rule | None:
        """The rule for an object of ``color`` and ``shape``: the exact shape's, else the colour's ``any``, else None."""
        exact = [r for r in self.rules if r.color == color and r.shape == shape]
        if exact:
            return exact[0]
        anyshape = [r for r in self.rules if r.color == color and r.shape == "any"]
        return anyshape[0] if anyshape else None

    @property
    def colors(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(r.color for r in self.rules))

    def to_yaml(self) -> dict[str, Any]:
        out = []
        for r in self.rules:
            entry: dict[str, Any] = {
                "color": r.color, "shape": r.shape,
                "place": {"center": [round(v, 6) for v in r.place.center], "size": [round(v, 6) for v in r.place.size]},
            }
            if r.learned is not None:
                learned: dict[str, Any] = {"how": r.learned.how}
                if r.learned.when:
                    learned["when"] = r.learned.when
                if r.learned.drop_xy is not None:
                    learned["drop"] = list(r.learned.drop_xy)
                if r.learned.frames:
                    learned["frames"] = r.learned.frames
                if r.learned.source:
                    learned["source"] = r.learned.source
                entry["learned"] = learned
            out.append(entry)
        return {"version": 1, "rules": out}


class _Place(FileModel):
    center: Vector2
    size: Size2


class _Learned(FileModel):
    how: Literal["demonstration", "manual"]
    when: Text = ""
    drop: Vector2 | None = None
    frames: PositiveInteger | None = None
    source: Text = ""


class _Rule(FileModel):
    color: Name
    shape: RuleShape = "any"
    place: _Place
    learned: _Learned | None = None


class RulesFile(FileModel):
    """The model of rules.yaml (see the module's docstring)."""

    version: Version1
    rules: list[_Rule]

    @model_validator(mode="after")
    def _one_rule_per_key(self) -> RulesFile:
        seen: set[tuple[str, str]] = set()
        for i, r in enumerate(self.rules):
            if (r.color, r.shape) in seen:
                raise KeyProblem(f"rules[{i}]", f"a second rule for color {r.color!r}, shape {r.shape!r}")
            seen.add((r.color, r.shape))
        return self


def _box(center: Sequence[float], size: Sequence[float]) -> Box2D:
    cx, cy = center
    sx, sy = size
    return Box2D((cx - sx / 2, cx + sx / 2), (cy - sy / 2, cy + sy / 2))


def load_rules(path: str | Path, colors: Sequence[str] | None = None) -> Rules:
    """Read rules.yaml.

    Args:
        colors: The cell's colours; a rule naming another colour is an error of the file.

    Raises:
        ConfigError: Missing, not YAML, or not a valid rules file (one line naming the file and key).
    """
    from wsort.errors import ConfigError

    model = load_model(path, RulesFile)
    rules = []
    for i, r in enumerate(model.rules):
        if colors is not None and r.color not in colors:
            raise ConfigError(path, f"rules[{i}].color", f"{r.color!r} is not a colour of the cell; known: {', '.join(colors)}")
        learned = None
        if r.learned is not None:
            lr = r.learned
            learned = Learned(how=lr.how, when=lr.when, drop_xy=(lr.drop[0], lr.drop[1]) if lr.drop else None,
                              frames=lr.frames or 0, source=lr.source)
        rules.append(Rule(color=r.color, shape=r.shape, place=_box(r.place.center, r.place.size), learned=learned))
    return Rules(tuple(rules))


def save_rules(path: str | Path, rules: Rules, header: str = "") -> Path:
    """Write ``rules`` atomically (temp file, fsync, rename); the result loads back with :func:`load_rules`."""
    return write_yaml(path, rules.to_yaml(), header=header)
