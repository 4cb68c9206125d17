"""Where the loop puts an object: the cell's pad of its colour, or the box of a sorting rule (rules.yaml).

Without rules, every colour that has a pad goes to that pad (the course task). With rules
(``wsort sort --rules FILE``), an object of colour ``c`` and shape ``s`` goes to the box of
``rules.target_for(c, s)``; an object no rule covers is *unknown*: the loop skips it and reports it, or stops
(``--on-unknown skip|stop``, the published sorting task's "unknown colour" signal).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from wsort.config import Box2D, Cell
from wsort.config.rules import Rule, Rules

OnUnknown = Literal["skip", "stop"]
ON_UNKNOWN = ("skip", "stop")
DEFAULT_SHAPE = "cube"
"""The shape of a detection that names none (today's detection sees cubes only)."""


def shape_of(detection: object) -> str:
    """The shape a detection reports (``shape``), or :data:`DEFAULT_SHAPE` when it reports none."""
    shape = getattr(detection, "shape", None)
    return shape if isinstance(shape, str) and shape else DEFAULT_SHAPE


def place_name(rule: Rule) -> str:
    """The name of a rule's place, as the planner and the event log know it: ``red`` (any shape), ``red ball``."""
    return rule.color if rule.shape == "any" else f"{rule.color} {rule.shape}"


@dataclass(frozen=True)
class Placing:
    """Where each (colour, shape) goes.

    Attributes:
        rules: The sorting rule (``from_pads``: one rule per pad, its colour, any shape).
        from_pads: The rule is the cell's pads (no rules.yaml).
        on_unknown: What the loop does with an object no rule covers.
    """

    rules: Rules
    from_pads: bool = True
    on_unknown: OnUnknown = "skip"

    @classmethod
    def of(cls, cell: Cell, rules: Rules | None = None, on_unknown: OnUnknown = "skip") -> Placing:
        """The placing of ``rules``, or of the cell's pads when ``rules`` is ``None``."""
        if rules is not None:
            return cls(rules, from_pads=False, on_unknown=on_unknown)
        pads = Rules(tuple(Rule(color=c, shape="any", place=pad.area) for c, pad in cell.pads.items()))
        return cls(pads, from_pads=True, on_unknown=on_unknown)

    @property
    def places(self) -> dict[str, Box2D]:
        """Every place by name (:func:`place_name`): the planner's targets."""
        return {place_name(r): r.place for r in self.rules.rules}

    def target(self, color: str, shape: str = DEFAULT_SHAPE) -> str | None:
        """The name of the place an object of ``color`` and ``shape`` goes to, or ``None`` (unknown)."""
        rule = self.rules.target_for(color, shape)
        return None if rule is None else place_name(rule)

    def describe(self, name: str) -> str:
        """``the red pad`` or ``the red box`` (for the event log)."""
        return f"the {name} {'pad' if self.from_pads else 'box'}"

    def unknown_reason(self, color: str, shape: str) -> str:
        """Why an object has no place: no pad of its colour, or no rule for its colour and shape."""
        if self.from_pads:
            return f"no pad for the colour {color!r} (pads: {', '.join(self.places)})"
        taught = ", ".join(f"{r.color} {r.shape}" for r in self.rules.rules) or "none"
        return f"unknown: no rule for a {color} {shape} (rules: {taught})"


__all__ = ["DEFAULT_SHAPE", "ON_UNKNOWN", "OnUnknown", "Placing", "place_name", "shape_of"]
