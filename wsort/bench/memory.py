"""The bench parent's own memory, sampled as results arrive: a long bench must not grow with its trial count.

:func:`rss_mb` reads the resident set size of this process (Linux ``/proc/self/statm``; elsewhere the peak
from ``getrusage``, which can only grow). :class:`MemoryTrace` keeps one sample per finished trial and sums
them up for bench.yaml's ``wall`` section (memory varies between identical runs).
"""

from __future__ import annotations

import os
import resource
import sys
from dataclasses import dataclass, field


def rss_mb() -> float:
    """This process's resident memory now [MiB] (its peak where the current value cannot be read)."""
    try:
        with open("/proc/self/statm", encoding="ascii") as fh:
            pages = int(fh.read().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux, bytes on macOS
        return peak / 2**20 if sys.platform == "darwin" else peak / 2**10


@dataclass
class MemoryTrace:
    """Samples of :func:`rss_mb`: one at the start, one after every result."""

    samples: list[float] = field(default_factory=list)

    def sample(self) -> None:
        self.samples.append(rss_mb())

    def summary(self) -> dict[str, float | int | None]:
        """``start``, ``after_10pct`` (after the first tenth of the results), ``end``, ``peak`` [MiB] and
        ``growth_after_10pct`` (end - after_10pct: what the rest of the bench added)."""
        if not self.samples:
            return {"samples": 0, "start": None, "after_10pct": None, "end": None, "peak": None,
                    "growth_after_10pct": None}
        tenth = self.samples[min(len(self.samples) - 1, max(1, (len(self.samples) - 1) // 10))]
        return {"samples": len(self.samples), "start": round(self.samples[0], 1), "after_10pct": round(tenth, 1),
                "end": round(self.samples[-1], 1), "peak": round(max(self.samples), 1),
                "growth_after_10pct": round(self.samples[-1] - tenth, 1)}
