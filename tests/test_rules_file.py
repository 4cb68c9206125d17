"""rules.yaml: round trip, the most specific rule wins, and bad files give one line naming the key."""

from __future__ import annotations

import pytest

from wsort.config.cell import Box2D
from wsort.config.rules import Learned, Rule, Rules, load_rules, save_rules
from wsort.errors import ConfigError


def _rules() -> Rules:
    return Rules((
        Rule("red", "cube", Box2D((0.0, 0.1), (0.2, 0.3))),
        Rule("red", "any", Box2D((0.3, 0.4), (0.2, 0.3)),
             Learned("demonstration", when="2026-12-19T18:30:00+00:00", drop_xy=(0.35, 0.25), frames=12, source="t")),
    ))


def test_round_trip_and_specific_rule_wins(tmp_path):
    path = save_rules(tmp_path / "rules.yaml", _rules())
    back = load_rules(path, colors=["red", "green"])
    assert [(r.color, r.shape, r.learned) for r in back.rules] == [(r.color, r.shape, r.learned) for r in _rules().rules]
    assert back.rules[1].place.x == pytest.approx((0.3, 0.4))
    assert back.target_for("red", "cube").place.center == pytest.approx((0.05, 0.25))
    assert back.target_for("red", "ball").shape == "any"
    assert back.target_for("green", "cube") is None


@pytest.mark.parametrize(("text", "needle"), [
    ("version: 1\nrules:\n  - {color: red, place: {center: [0, 0], size: [0.1, 0.1]}}\n"
     "  - {color: red, place: {center: [1, 0], size: [0.1, 0.1]}}\n", "rules[1]: a second rule"),
    ("version: 1\nrules:\n  - {color: pink, place: {center: [0, 0], size: [0.1, 0.1]}}\n", "rules[0].color"),
    ("version: 1\nrules:\n  - {color: red, shape: cone, place: {center: [0, 0], size: [0.1, 0.1]}}\n", "rules[0].shape"),
    ("version: 1\nrules:\n  - {color: red, place: {center: [0, 0], size: [0, 0.1]}}\n", "rules[0].place.size"),
    ("version: 1\nrules:\n  - {color: red, place: {center: [0, 0], size: [0.1, 0.1]}, colour: x}\n", "rules[0].colour"),
])
def test_bad_rules_file_names_the_key(tmp_path, text, needle):
    path = tmp_path / "rules.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_rules(path, colors=["red"])
    assert needle in str(err.value) and "\n" not in str(err.value)
