"""Issue 16: faults injected by a wrapper around the simulated cell; the loop notices, recovers, reports.

Every run: the random scenario, seed 2, two cubes (a green and a blue one). Each fault's cube is chosen by the
fault wrapper from the seed; the tests find it in the fault log (scoring's view), never tell the loop.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from wsort.config import Cell
from wsort.sim.episode import SortResult, run_sort

SCENE = {"seed": 2, "cubes": 2}


def run(cell: Cell, fault: str, **kw: object) -> SortResult:
    return run_sort(cell, "random", faults=fault, **SCENE, **kw)  # type: ignore[arg-type]


def faulted(res: SortResult, name: str) -> tuple[list[int], list[int]]:
    """Indices of the cubes the fault hit, and of the others."""
    hit = [i for i, f in enumerate(res.fates) if name in f.faults]
    return hit, [i for i in range(len(res.cubes)) if i not in hit]


def test_slip_the_dropped_cube_is_picked_again_and_sorted(run_cli, tmp_path: Path) -> None:
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "random", "--seed", "2", "--cubes", "2", "--fault", "slip", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    assert [f["name"] for f in doc["faults"]] == ["slip"]
    hit = [c for c in doc["cubes"] if c["faults"] == ["slip"]]
    assert len(hit) == 1 and hit[0]["fate"] == "sorted" and hit[0]["picks"] == 2, doc["cubes"]
    assert "lost on the way to the pad" in hit[0]["detail"]  # the placement check noticed
    assert all(c["fate"] == "sorted" for c in doc["cubes"]) and doc["success"] is True


def test_bump_the_pushed_cube_is_re_detected_and_sorted(cell: Cell) -> None:
    res = run(cell, "bump")
    hit, others = faulted(res, "bump")
    assert len(hit) == 1 and res.success, res.fates
    fate = res.fates[hit[0]]
    assert fate.fate == "sorted" and "grasp failed" in fate.detail and fate.picks == 2, fate  # the grasp check
    assert all(res.fates[i].fate == "sorted" for i in others)


def test_light_changes_between_captures_and_every_cube_is_sorted(cell: Cell) -> None:
    res = run(cell, "light")
    changes = [r for r in res.faults if r.name == "light"]
    assert len(changes) >= 1 and "to warm" in changes[0].detail, res.faults
    assert res.success and all(f.fate == "sorted" for f in res.fates)


def test_noise_every_cube_is_sorted(cell: Cell) -> None:
    res = run(cell, "noise")
    assert [r.name for r in res.faults] == ["noise"]
    assert res.success and all(f.fate == "sorted" for f in res.fates)


def test_occlude_the_hidden_cube_is_seen_at_a_later_capture(cell: Cell) -> None:
    res = run(cell, "occlude")
    hit, others = faulted(res, "occlude")
    assert len(hit) == 1 and len(res.detection_error_mm) == 1  # the first capture saw one cube of two
    assert res.success and res.fates[hit[0]].fate == "sorted" and res.fates[others[0]].fate == "sorted"


def test_missing_cube_is_reported_missing_and_the_other_sorted(cell: Cell) -> None:
    res = run(cell, "missing")
    hit, others = faulted(res, "missing")
    assert len(res.cubes) == 2 and len(hit) == 1 and not res.success
    fate = res.fates[hit[0]]
    assert fate.fate == "missing" and "the loop noticed" in fate.detail, fate
    assert res.cubes[hit[0]].sorted is False and res.fates[others[0]].fate == "sorted"
    doc = res.to_yaml()
    assert doc["cubes"][hit[0]]["fate"] == "missing"


def test_hang_the_loop_times_out_and_reports_the_run(cell: Cell, tmp_path: Path) -> None:
    t0 = time.perf_counter()
    res = run(cell, "hang", command_timeout_s=3.0)
    assert time.perf_counter() - t0 < 60
    assert res.stopped is not None and "did not answer" in res.stopped
    fates = sorted(f.fate for f in res.fates)
    assert fates == ["sorted", "stopped"], res.fates  # the cube placed before the hang stays sorted
    stopped = next(f for f in res.fates if f.fate == "stopped")
    assert "did not answer" in stopped.detail
    out = res.write(tmp_path / "r.yaml")
    assert yaml.safe_load(out.read_text())["stopped"] == res.stopped


def test_same_inputs_and_seed_give_the_same_results_yaml(run_cli, tmp_path: Path) -> None:
    docs = []
    for i in range(2):
        out = tmp_path / f"r{i}.yaml"
        r = run_cli("sort", "--scenario", "random", "--seed", "2", "--cubes", "2", "--fault", "noise", "--out", out)
        assert r.exit_code == 0, r.output
        doc = yaml.safe_load(out.read_text())
        for wall in ("wall_time_s", "planning_ms"):  # real time: the only fields that may differ
            doc.pop(wall)
        docs.append(doc)
    assert docs[0] == docs[1]


@pytest.mark.parametrize("text", ["slip,gremlin", "SLIP"])
def test_unknown_faults_are_refused(text: str) -> None:
    from wsort.errors import InputError
    from wsort.sim.faults import parse_faults

    with pytest.raises(InputError, match="--fault"):
        parse_faults(text)
    assert parse_faults("slip, bump,slip") == ("slip", "bump")


def test_jam_the_tool_that_did_not_let_go_is_closed_and_opened_again(run_cli, tmp_path: Path) -> None:
    """The fingers stay closed on the cube at the first release: the loop sees the gap, closes them and opens them
    again, and the cube stays on its pad (measured in physics). Without the check the arm carries it off."""
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "random", "--seed", "2", "--cubes", "2", "--fault", "jam", "--out", out)
    assert r.exit_code == 0, r.output
    assert "the tool did not let go at 1 release: closed and opened again" in " ".join(r.output.split())
    doc = yaml.safe_load(out.read_text())
    assert [f["name"] for f in doc["faults"]] == ["jam"] and doc["release_retries"] == 1
    assert any("did not let go (the fingers stopped at 20." in e["message"] for e in doc["events"]), doc["events"]
    assert doc["success"] is True and all(c["fate"] == "sorted" for c in doc["cubes"]) and not doc["collisions"]


def test_a_tool_that_never_lets_go_stops_the_run(cell: Cell, monkeypatch: pytest.MonkeyPatch) -> None:
    """Jammed at every release: after two more tries the run stops, reported (moving on would carry the cube)."""
    from wsort.sim.faults import FaultyCell

    monkeypatch.setattr(FaultyCell, "_on", lambda self, name: name in self.faults)  # every time, not once
    res = run(cell, "jam")
    assert res.release_retries == 2 and not res.success
    assert res.stopped is not None and "the tool did not let go" in res.stopped, res.stopped


def test_jam_a_suction_cup_whose_vacuum_stayed_on_is_switched_off_and_on_and_off_again() -> None:
    """The iiwa's cup: the vacuum switch still sees the seal after the release; switched again, the cube stays."""
    from wsort.config import load_cell

    res = run(load_cell(robot="iiwa14"), "jam")
    assert [r.detail for r in res.faults] == ["the vacuum stayed on at a release"]
    assert res.release_retries == 1 and res.success, res.fates
    assert any("did not let go (the vacuum still seals)" in e.message for e in res.events)
