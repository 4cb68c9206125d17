"""Detection speed on a 640x480 capture (pytest-benchmark; run with --benchmark-enable to time it)."""

from __future__ import annotations

import pytest

from wsort.config import Cell
from wsort.sim.capture import capture_sim
from wsort.vision import auto_tune, canonical_hues, detect, roi_from_frame

MAX_MEDIAN_S = 0.005  # [s]


def test_detect_speed(benchmark: pytest.FixtureRequest, cell: Cell) -> None:
    tune = capture_sim(cell, "ABC", 0, "neutral")
    cfg, _ = auto_tune(tune.image, roi_from_frame(tune, cell), canonical_hues=canonical_hues(cell.colors))
    frame = capture_sim(cell, "random", 3, "neutral", cubes=5)
    assert frame.image.shape == (480, 640, 3)
    dets = benchmark(detect, frame.image, cfg)
    assert len(dets) == 5
    if not benchmark.disabled:
        assert benchmark.stats.stats.median <= MAX_MEDIAN_S
