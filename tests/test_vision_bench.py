"""Detection speed on a 640x480 frame (pytest-benchmark; run with --benchmark-enable to time it).

The median is reported (README), not asserted: on a shared host a timed assert fails for the neighbours' load.
"""

from __future__ import annotations

import pytest

from wsort.config import Cell
from wsort.sim.capture import capture_sim
from wsort.vision import auto_tune, canonical_hues, detect, roi_from_frame


def test_detect_speed(benchmark: pytest.FixtureRequest, cell: Cell) -> None:
    tune = capture_sim(cell, "ABC", 0, "neutral")
    cfg, _ = auto_tune(tune.image, roi_from_frame(tune, cell), canonical_hues=canonical_hues(cell.colors))
    frame = capture_sim(cell, "random", 3, "neutral", cubes=5)
    assert frame.image.shape == (480, 640, 3)
    dets = benchmark(detect, frame.image, cfg)
    assert len(dets) == 5


def test_detect_speed_photo_like(benchmark: pytest.FixtureRequest, cell: Cell) -> None:
    """The same on a photo-like frame of 12-15 cubes (tests/photoset.py 'crowded'), tuned on itself."""
    from photoset import make_scene

    from wsort.vision.geometry import cube_area_from_pose

    s = make_scene("crowded", 0)
    f = s.frame()
    assert f.T_camera_to_base is not None
    cfg, _ = auto_tune(s.image, roi_from_frame(f, cell), canonical_hues=canonical_hues(cell.colors),
                       cube_area_px=cube_area_from_pose(f.camera, f.T_camera_to_base, cell))
    dets = benchmark(detect, s.image, cfg)
    assert len(dets) == sum(c.visible for c in s.cubes)
