"""Vision off the simulator: auto-tune and detect on the photo-like set (tests/photoset.py), one image at a time.

Every image is tuned on itself (ROI and cube size from its camera pose, as ``tune-hsv --auto`` does with a
sidecar), then detected. What must hold, over the whole set: at least 98 % of the visible cubes found within
1.5 px with the right colour, no spurious detection (a distractor, a covered cube, a pen ...), every colour
present found and every missing one named in a warning. The per-kind table is printed with ``-s``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import pytest
import yaml
from photoset import KINDS, SCENES_PER_KIND, TRUTH_PATH, Scene, all_scenes, make_scene, truth_document

from wsort.config import Cell, load_cell
from wsort.vision import auto_tune, canonical_hues, detect, roi_from_frame
from wsort.vision.geometry import cube_area_from_pose

MAX_CENTRE_ERROR_PX = 1.5
MIN_RECALL = 0.98  # over the whole set (the bar)
MIN_RECALL_PER_KIND = 0.9  # no kind of scene may fall far behind
MIN_RECALL_WITHOUT_GEOMETRY = 0.98  # the square-blob mode instead of the camera pose


@cache
def _cell() -> Cell:
    return load_cell()


@dataclass(frozen=True)
class Outcome:
    visible: int
    found: int
    spurious: int
    colours_ok: bool
    missing_named: bool


def evaluate(scene: Scene, geometry: bool = True) -> Outcome:
    cell = _cell()
    f = scene.frame()
    assert f.T_camera_to_base is not None
    area = cube_area_from_pose(f.camera, f.T_camera_to_base, cell) if geometry else None
    cfg, rep = auto_tune(scene.image, roi_from_frame(f, cell), canonical_hues=canonical_hues(cell.colors),
                         cube_area_px=area, expected=list(cell.colors))
    dets = detect(scene.image, cfg)
    used: set[int] = set()
    found = 0
    for c in (c for c in scene.cubes if c.visible):
        cands = [(math.hypot(d.u - c.u, d.v - c.v), j) for j, d in enumerate(dets) if j not in used and d.color == c.color]
        best = min(cands, default=None)
        if best is not None and best[0] <= MAX_CENTRE_ERROR_PX:
            used.add(best[1])
            found += 1
    missing = set(cell.colors) - set(scene.colours)
    return Outcome(sum(c.visible for c in scene.cubes), found, len(dets) - len(used),
                   set(scene.colours) <= set(cfg.colors),
                   all(any(w.startswith(f"{m}:") for w in rep.warnings) for m in missing))


@cache
def outcomes() -> dict[str, Outcome]:
    return {f"{k}-{i}": evaluate(make_scene(k, i)) for k, i in all_scenes()}


def test_the_set_is_what_its_ground_truth_file_says() -> None:
    """The generator is deterministic and matches the shipped ground truth (tests/data/photoset_truth.yaml)."""
    shipped = yaml.safe_load(TRUTH_PATH.read_text())
    assert len(KINDS) >= 12 and shipped == truth_document()
    counts = [len(s["cubes"]) for s in shipped["scenes"]]
    assert max(counts) >= 12 and min(counts) >= 4
    assert any(not c["visible"] for s in shipped["scenes"] for c in s["cubes"])  # covered cubes are in it


@pytest.mark.parametrize("kind", list(KINDS))
def test_each_kind_finds_its_colours_and_nothing_else(kind: str) -> None:
    res = [outcomes()[f"{kind}-{i}"] for i in range(SCENES_PER_KIND)]
    assert all(r.spurious == 0 for r in res), res
    assert all(r.missing_named for r in res), res
    assert all(r.colours_ok for r in res), res
    assert sum(r.found for r in res) >= MIN_RECALL_PER_KIND * sum(r.visible for r in res), res


def test_the_whole_set(capsys: pytest.CaptureFixture[str]) -> None:
    """>= 98 % recall within 1.5 px, no spurious detection, every colour found or named (printed with -s)."""
    per_kind: dict[str, list[Outcome]] = {}
    for name, o in outcomes().items():
        per_kind.setdefault(name.rsplit("-", 1)[0], []).append(o)
    lines = ["| kind of scene | cubes | found | recall | spurious | precision |", "|---|---|---|---|---|---|"]
    for kind, res in per_kind.items():
        v, f, s = sum(r.visible for r in res), sum(r.found for r in res), sum(r.spurious for r in res)
        lines.append(f"| {kind} | {v} | {f} | {100 * f / v:.1f} % | {s} | {100 * f / max(f + s, 1):.1f} % |")
    v = sum(o.visible for o in outcomes().values())
    f = sum(o.found for o in outcomes().values())
    s = sum(o.spurious for o in outcomes().values())
    lines.append(f"| all ({len(outcomes())} images) | {v} | {f} | {100 * f / v:.1f} % | {s} | "
                 f"{100 * f / max(f + s, 1):.1f} % |")
    ok = sum(o.colours_ok for o in outcomes().values())
    lines.append(f"every present colour found in {ok} of {len(outcomes())} images")
    with capsys.disabled():
        print("\n" + "\n".join(lines))
    assert s == 0
    assert all(o.missing_named for o in outcomes().values())
    assert all(o.colours_ok for o in outcomes().values())
    assert f / v >= MIN_RECALL


def test_without_geometry_the_square_blob_mode_gives_the_size() -> None:
    """No camera pose: the cube's size is the mode of the square blobs, also for a closer and a farther camera."""
    for kind in ("grey", "closer", "farther", "touching"):
        s = make_scene(kind, 0)
        f = s.frame()
        assert f.T_camera_to_base is not None
        _, rep = auto_tune(s.image, roi_from_frame(f, _cell()), canonical_hues=canonical_hues(_cell().colors))
        truth = cube_area_from_pose(f.camera, f.T_camera_to_base, _cell())
        assert rep.area_source.startswith("mode of")
        assert abs(rep.cube_area_px / truth - 1) < 0.15, (kind, rep.cube_area_px, truth)


def test_without_geometry_the_whole_set_still_holds(capsys: pytest.CaptureFixture[str]) -> None:
    """No sidecar, no calibration: the size from the square blobs' mode; the same bars as with geometry."""
    res = [evaluate(make_scene(k, i), geometry=False) for k, i in all_scenes()]
    v, f, s = sum(r.visible for r in res), sum(r.found for r in res), sum(r.spurious for r in res)
    with capsys.disabled():
        print(f"\nwithout geometry: {f} of {v} cubes ({100 * f / v:.1f} %), {s} spurious, every present colour "
              f"in {sum(r.colours_ok for r in res)} of {len(res)} images")
    assert s == 0
    assert all(r.missing_named for r in res) and all(r.colours_ok for r in res)
    assert f / v >= MIN_RECALL_WITHOUT_GEOMETRY
