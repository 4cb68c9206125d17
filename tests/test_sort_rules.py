"""``wsort sort --rules``: objects go to their rule's box, an unknown colour is skipped (or stops the run), bad
rules.yaml is one line and exit code 2. Through the real entry point, scored in physics."""

from __future__ import annotations

import yaml

from wsort.config.cell import Box2D
from wsort.config.rules import Rule, Rules, save_rules

# red and blue on their pads' boxes, green on a box of its own on the bare table (no pad there)
GREEN_BOX = Box2D((0.01, 0.09), (0.18, 0.26))


def _rules(tmp_path):
    return save_rules(tmp_path / "rules.yaml", Rules((
        Rule("red", "any", Box2D((0.07, 0.17), (-0.29, -0.20))),
        Rule("blue", "cube", Box2D((0.07, 0.17), (0.20, 0.29))),
        Rule("green", "any", GREEN_BOX),
    )))


def test_sort_by_rules_skips_and_reports_the_unknown_colour(run_cli, tmp_path):
    out = tmp_path / "results.yaml"
    res = run_cli("sort", "--scenario", "ABCY", "--rules", _rules(tmp_path), "--out", out)
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load(out.read_text())
    assert doc["success"] is True and doc["on_unknown"] == "skip"
    assert doc["unknown"] == ["yellow cube at (0.270, -0.100)"]
    cubes = {c["color"]: c for c in doc["cubes"]}
    assert cubes["green"]["sorted"] and cubes["green"]["pad"] == "green"
    assert GREEN_BOX.contains(*cubes["green"]["final"][:2], margin=0.005)  # physics: inside the box, not the pad
    assert cubes["blue"]["pad"] == "blue cube" and cubes["red"]["sorted"]
    assert not cubes["yellow"]["sorted"] and cubes["yellow"]["final"][:2] == [0.27, -0.1]  # left where it was
    assert any("unknown: no rule for a yellow cube" in e["message"] for e in doc["events"])
    assert "unknown (skip): yellow cube" in res.out


def test_on_unknown_stop_ends_the_run_reported(run_cli, tmp_path):
    out = tmp_path / "results.yaml"
    res = run_cli("sort", "--scenario", "ABCY", "--rules", _rules(tmp_path), "--on-unknown", "stop", "--out", out)
    assert res.exit_code == 1, res.output
    doc = yaml.safe_load(out.read_text())
    assert doc["stopped"].startswith("an unknown object: yellow cube") and doc["picks"] == 0


def test_bad_rules_input_is_one_line_exit_2(run_cli, tmp_path):
    bad = tmp_path / "rules.yaml"
    bad.write_text("version: 1\nrules:\n  - {color: purple, place: {center: [0.1, 0.2], size: [0.1, 0.1]}}\n")
    res = run_cli("sort", "--rules", bad)
    assert res.exit_code == 2 and "rules[0].color" in res.err and str(bad) in res.err
    assert len(res.err.strip().splitlines()) == 1 and "Traceback" not in res.output
    bad.write_text("version: 1\nrules: [\n")
    res = run_cli("sort", "--rules", bad)
    assert res.exit_code == 2 and len(res.err.strip().splitlines()) == 1, res.output
    res = run_cli("sort", "--on-unknown", "maybe")
    assert res.exit_code == 2 and "--on-unknown" in res.err
