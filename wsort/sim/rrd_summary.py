"""What a Rerun recording holds: per entity its rows and time range on the simulated timeline, read back with
rerun's own reader (``rerun.chunk.RrdReader``). ``wsort view FILE.rrd --summary`` prints it; tests check
recordings with it."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from wsort.errors import InputError
from wsort.sim.recording import TIMELINE, import_rerun


@dataclass
class EntitySummary:
    """One entity of a recording.

    Attributes:
        rows: Rows logged on the simulated timeline (one per event, image, sample...).
        static: Rows logged as static (geometry, series styles).
        t_min, t_max: Its first and last time on the simulated timeline [s] (``None``: static only).
        components: Component columns seen, e.g. ``"Transform3D:translation"``.
        texts: The text of its text-log rows, in order.
    """

    rows: int = 0
    static: int = 0
    t_min: float | None = None
    t_max: float | None = None
    components: set[str] = field(default_factory=set)
    texts: list[str] = field(default_factory=list)


def summarize(path: str | Path) -> dict[str, EntitySummary]:
    """Per entity path (without the leading ``/``) what the recording at ``path`` holds.

    Raises:
        InputError: Rerun is not installed, or the file is missing or not a recording.
    """
    import_rerun("wsort view")
    from rerun.chunk import RrdReader

    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: recording not found")
    try:
        chunks = RrdReader(p).stream().to_chunks()
    except Exception as exc:  # rerun raises its own error types for a file that is not an RRD
        raise InputError(f"{p}: not a Rerun recording ({exc})") from None
    out: dict[str, EntitySummary] = {}
    texts: list[tuple[int, str, str]] = []  # (time [ns], entity, text) to order text rows over chunks
    for chunk in chunks:
        ent = chunk.entity_path.lstrip("/")
        if ent.startswith("__"):
            continue
        s = out.setdefault(ent, EntitySummary())
        batch = chunk.to_record_batch()
        names = batch.schema.names
        s.components.update(n for n in names if ":" in n)
        if chunk.is_static:
            s.static += chunk.num_rows
            continue
        if TIMELINE not in names:
            continue
        ts = [v.value for v in batch.column(TIMELINE)]
        s.rows += len(ts)
        lo, hi = min(ts) / 1e9, max(ts) / 1e9
        s.t_min = lo if s.t_min is None else min(s.t_min, lo)
        s.t_max = hi if s.t_max is None else max(s.t_max, hi)
        if "TextLog:text" in names:
            for t, v in zip(ts, batch.column("TextLog:text").to_pylist(), strict=True):
                texts.append((t, ent, v[0] if isinstance(v, list) else v))
    for _, ent, text in sorted(texts, key=lambda x: x[0]):
        out[ent].texts.append(text)
    return out


__all__ = ["EntitySummary", "summarize"]
