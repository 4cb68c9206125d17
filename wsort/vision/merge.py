"""Merging a newly tuned (or imported) configuration into the existing ``vision.yaml``.

A first image rarely shows every colour: tuning on it must not throw away the colours it does not
show. The merge keeps the existing file's colours, replaces those that were tuned again (in place, so
the detection order stays), appends new ones, and takes the new ROI and cube size. A kept colour whose
HSV box now overlaps a new one would make the file contradict itself: it is left out, with a note.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from wsort.vision.thresholds import ColorRange, VisionConfig, color_overlap


@dataclass(frozen=True)
class Merge:
    """The merged configuration and what happened to each colour.

    Attributes:
        config: The configuration to write.
        updated: Colours of the existing file that were replaced by the new ones.
        added: New colours.
        kept: Colours of the existing file kept as they were.
        dropped: Kept colours left out, with why.
    """

    config: VisionConfig
    updated: tuple[str, ...]
    added: tuple[str, ...]
    kept: tuple[str, ...]
    dropped: tuple[str, ...]


def merge_vision(existing: VisionConfig | None, new: VisionConfig, replace: bool = False) -> Merge:
    """``new`` merged into ``existing`` (or ``new`` alone when ``replace`` or there is no existing file)."""
    if existing is None or replace:
        return Merge(new, (), tuple(new.colors), (), ())
    colors: dict[str, ColorRange] = {}
    updated, kept, dropped = [], [], []
    for name, rng in existing.colors.items():
        if name in new.colors:
            colors[name] = new.colors[name]
            updated.append(name)
            continue
        clash = next(((other, w) for other, o in new.colors.items() if (w := color_overlap(rng, o)) is not None), None)
        if clash is not None:
            dropped.append(f"{name}: its box overlaps the new {clash[0]} ({clash[1]}); set it again with "
                           f"--color {name} or tune on an image that shows it")
            continue
        colors[name] = rng
        kept.append(name)
    added = [n for n in new.colors if n not in existing.colors]
    for name in added:
        colors[name] = new.colors[name]
    cfg = dataclasses.replace(new, colors=colors, open_px=existing.open_px, close_px=existing.close_px,
                              shapes=existing.shapes)
    return Merge(cfg, tuple(updated), tuple(added), tuple(kept), tuple(dropped))
