"""Detection's shortcuts give what the plain way gives: traced components against OpenCV's labelling, and the
mosaic of candidate boxes against each box on its own."""

from __future__ import annotations

import importlib

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from photoset import make_scene

from wsort.config import Cell
from wsort.sim.capture import capture_sim
from wsort.vision import auto_tune, canonical_hues, detect_all, roi_from_frame
from wsort.vision import mosaic as mosaic_module
from wsort.vision.geometry import cube_area_from_pose

detect_module = importlib.import_module("wsort.vision.detect")  # the package re-exports detect(), the function


def _labelled(mask: np.ndarray, min_area: float) -> list[tuple[tuple[int, int, int, int], int, bytes]]:
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    out = []
    for i in range(1, n):
        x, y, w, h, area = stats[i].tolist()
        if area >= min_area:
            out.append(((x, y, w, h), area, (labels[y:y + h, x:x + w] == i).tobytes()))
    return sorted(out)


@settings(max_examples=150, deadline=None, derandomize=True)
@given(st.integers(0, 2**32 - 1), st.integers(1, 12), st.booleans())
def test_components_match_labelling(seed: int, blobs: int, ring: bool) -> None:
    """Squares, discs and a ring around an island (nested components: their boxes overlap), touching or not."""
    rng = np.random.default_rng(seed)
    mask = np.zeros((60, 90), np.uint8)
    for _ in range(blobs):
        x, y, r = (int(v) for v in rng.integers((0, 0, 1), (90, 60, 9)))
        if rng.random() < 0.5:
            cv2.rectangle(mask, (x - r, y - r), (x + r, y + r), 255, cv2.FILLED)
        else:
            cv2.circle(mask, (x, y), r, 255, cv2.FILLED)
    if ring:
        cv2.circle(mask, (45, 30), 14, 255, 3)
        cv2.circle(mask, (45, 30), 3, 255, cv2.FILLED)
    min_area = float(rng.integers(1, 40))
    got = sorted((c.box, c.area, c.inside.tobytes()) for c in detect_module._components(mask, min_area))
    assert got == _labelled(mask, min_area)


def _frames(cell: Cell) -> list[tuple[np.ndarray, object]]:
    tune = capture_sim(cell, "ABC", 0, "neutral")
    cfg, _ = auto_tune(tune.image, roi_from_frame(tune, cell), canonical_hues=canonical_hues(cell.colors))
    out: list[tuple[np.ndarray, object]] = [(capture_sim(cell, "random", s, "neutral", cubes=6).image, cfg) for s in range(3)]
    for kind in ("touching", "crowded", "distractors", "covered"):
        s = make_scene(kind, 0)
        f = s.frame()
        assert f.T_camera_to_base is not None
        c, _ = auto_tune(s.image, roi_from_frame(f, cell), canonical_hues=canonical_hues(cell.colors),
                         cube_area_px=cube_area_from_pose(f.camera, f.T_camera_to_base, cell))
        out.append((s.image, c))
    return out


def test_mosaic_matches_box_by_box(cell: Cell, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every candidate in one mosaic, or each on its own (no box shared): the same cubes and rejections."""
    frames = _frames(cell)
    shared = [detect_all(img, cfg) for img, cfg in frames]  # type: ignore[arg-type]
    monkeypatch.setattr(mosaic_module, "MAX_SHARED_BOX_AREAS", 0.0)
    alone = [detect_all(img, cfg) for img, cfg in frames]  # type: ignore[arg-type]
    assert sum(len(r.detections) for r in shared) > 30
    assert sum(len(r.rejected) for r in shared) > 0
    assert shared == alone
