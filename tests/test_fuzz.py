"""Issue 16: fuzzing calibration.yaml's loader and the command line's options (hypothesis, derandomized).

No input may give a traceback, a hang or a crash signal; every rejection is exit code 2 with one line.
"""

from __future__ import annotations

import contextlib
import copy
import math
import signal
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wsort.calibration import load_calibration
from wsort.errors import WsortError
from wsort.resources import calib_path


def fuzz(examples: int) -> settings:
    """Derandomized (the same examples on every run), no example database, no per-example deadline."""
    return settings(derandomize=True, deadline=None, database=None, max_examples=examples,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

HANG_S = 30  # [s] one example taking longer than this is a hang

VALID = yaml.safe_load(calib_path("calibration.yaml").read_text())
FOLDER = Path(tempfile.mkdtemp(prefix="wsort-fuzz-"))

scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                     st.dictionaries(st.text(max_size=6), inner, max_size=3)),
                      max_leaves=12)


@contextlib.contextmanager
def no_hang() -> Iterator[None]:
    def alarm(*_: object) -> None:
        raise TimeoutError(f"no answer within {HANG_S} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(HANG_S)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path of a nested document (mappings and lists)."""
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


PATHS = _paths(VALID)


@st.composite
def mutated(draw: st.DrawFn) -> Any:
    """The shipped calibration with a few values replaced by anything, or keys deleted."""
    doc = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS))
        parent = doc
        try:
            for k in path[:-1]:
                parent = parent[k]
            if draw(st.booleans()) and isinstance(parent, dict):
                parent.pop(path[-1], None)
            else:
                parent[path[-1]] = draw(values)
        except (KeyError, IndexError, TypeError):
            continue
    return doc


def _load_or_refuse(text: str | bytes, name: str) -> None:
    p = FOLDER / name
    p.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "surrogatepass"))
    with no_hang():
        try:
            cal = load_calibration(p)
        except WsortError as exc:
            msg = str(exc)
            assert msg.startswith(str(p)) and "\n" not in msg, msg  # names the file, one line
            return
    # a calibration that loads maps its own points and the image to finite table positions
    uv = np.vstack([cal.fit_uv.reshape(-1, 2), [[0.0, 0.0], [639.0, 479.0]] if cal.model.K is not None else
                    np.zeros((0, 2))])
    if len(uv):
        with np.errstate(all="raise"):
            assert np.all(np.isfinite(cal.pixel_to_table(uv)))


@given(mutated())
@fuzz(100)
def test_calibration_loader_refuses_or_loads_a_usable_map(doc: Any) -> None:
    try:
        text = yaml.safe_dump(doc)
    except (yaml.YAMLError, ValueError):
        return
    _load_or_refuse(text, "mutated.yaml")


@given(st.one_of(st.binary(max_size=200), st.text(max_size=200)))
@fuzz(80)
def test_calibration_loader_on_arbitrary_bytes(data: bytes | str) -> None:
    _load_or_refuse(data, "raw.yaml")


def _one_line_2(r: Any) -> None:
    assert r.exit_code == 2, r.output
    assert r.err.strip() and r.err.strip().count("\n") == 0 and "Traceback" not in r.output, r.err


OPTIONS = [
    ("capture", "--seed"), ("capture", "--distortion"), ("capture", "--noise"), ("capture", "--cubes"),
    ("capture", "--scenario"), ("capture", "--lighting"), ("capture", "--camera"), ("capture", "--robot"),
    ("sort", "--vmax"), ("sort", "--amax"), ("sort", "--fault"), ("sort", "--seed"), ("sort", "--planner"),
    ("sort", "--scenario"), ("sort", "--cubes"), ("sort", "--calib"), ("sort", "--vision"), ("sort", "--command-timeout"),
    ("detect", "--seed"), ("detect", "--distortion"), ("detect", "--noise"), ("detect", "--calib"),
    ("calibrate", "--points"), ("calibrate", "--method"), ("calibrate", "--distortion"), ("calibrate", "--holdout"),
    ("calibrate", "--color"), ("tune-hsv", "--roi"), ("tune-hsv", "--hmin"), ("tune-hsv", "--smax"),
    ("tune-hsv", "--margin"), ("tune-hsv", "--hue-scale"),
]
option_values = st.one_of(
    st.text(max_size=20),
    st.integers(-2**70, 2**70).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32), min_size=1, max_size=7).map(
        lambda xs: ",".join(f"{x:g}" if math.isfinite(x) else str(x) for x in xs)),
    st.sampled_from(["ABC", "random", "all", "slip,bump", "hang", "3.14159", "1,2,3,4,5,6", "0", "-1", "nan,0"]),
)


@given(st.sampled_from(OPTIONS), option_values)
@fuzz(80)
def test_cli_options_are_refused_with_one_line(run_cli, option: tuple[str, str], value: str) -> None:
    """Any value of any option, with an output folder that does not exist: every run ends in a one-line
    refusal (exit 2) before any physics, whichever check comes first."""
    command, name = option
    missing = FOLDER / "no-such-folder"
    out = {"capture": "c.png", "sort": "r.yaml", "detect": "d.yaml", "calibrate": "cal.yaml", "tune-hsv": "v.yaml"}
    extra = {"detect": ["--capture"], "tune-hsv": ["--color", "red"]}.get(command, [])
    if "\x00" in value:
        value = value.replace("\x00", "")
    with no_hang():
        r = run_cli(command, *extra, name, value, "--out", missing / out[command])
    _one_line_2(r)


@pytest.fixture(scope="module")
def capture_png() -> Path:
    from wsort.config import load_cell
    from wsort.sim.capture import capture_sim

    png = FOLDER / "abc.png"
    capture_sim(load_cell()).save(png)
    return png


@given(mutated())
@fuzz(15)
def test_detect_with_a_fuzzed_calibration(run_cli, capture_png: Path, doc: Any) -> None:
    cal = FOLDER / "cli-cal.yaml"
    try:
        cal.write_text(yaml.safe_dump(doc))
    except (yaml.YAMLError, ValueError):
        return
    with no_hang():
        r = run_cli("detect", capture_png, "--calib", cal, "--out", FOLDER / "d.yaml", "--json")
    if r.exit_code != 0:
        _one_line_2(r)
    else:
        assert "NaN" not in r.out and "Infinity" not in r.out, r.out
