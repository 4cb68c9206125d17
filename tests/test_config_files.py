"""The data files reject mistakes: an unknown key or a wrong type in any file kind is one line naming the file
and the key, exit code 2 (through the real entry point); random documents fail only with a ConfigError."""

from __future__ import annotations

import copy
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wsort.camera import Frame, PinholeCamera, load_frame
from wsort.config import Cell, get_scenario, lighting_names, load_cell, load_lighting, load_scenarios
from wsort.errors import ArgumentError, ConfigError, UnknownNameError
from wsort.resources import data_path, project_root
from wsort.robots import load_robot

IMAGE_SIZE = (64, 48)  # [px] width, height of the test image of a sidecar


def _read(path: Path) -> Any:
    return yaml.safe_load(path.read_text())


def _set(doc: Any, key: str, value: Any) -> Any:
    """``doc`` with the dotted ``key`` (``a.b[0].c``) set to ``value``."""
    parts = [int(p) if p.isdigit() else p for p in key.replace("[", ".").replace("]", "").split(".")]
    node = doc
    for p in parts[:-1]:
        node = node[p]
    node[parts[-1]] = value
    return doc


def _sidecar_doc() -> dict[str, Any]:
    w, h = IMAGE_SIZE
    K = np.array([[50.0, 0.0, w / 2], [0.0, 50.0, h / 2 - 1], [0.0, 0.0, 1.0]])
    frame = Frame(np.zeros((h, w, 3), np.uint8), PinholeCamera(w, h, K), T_camera_to_base=np.eye(4),
                  q=np.zeros(6), lighting="neutral", scenario="ABC", seed=0)
    return frame.sidecar("capture.png")


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A copy of the project's data/ under $WSORT_ROOT, so a command reads its scenarios and lighting files
    (the caches of the project root and of robots by name are cleared on the way in and out)."""
    root = tmp_path / "root"
    shutil.copytree(data_path(), root / "data")
    monkeypatch.setenv("WSORT_ROOT", str(root))
    project_root.cache_clear()
    load_robot.cache_clear()
    yield root / "data"
    monkeypatch.delenv("WSORT_ROOT")
    project_root.cache_clear()
    load_robot.cache_clear()


# one case per file kind and mistake: the file (relative to tmp_path), the dotted key, its new value
CASES = {
    "cell-unknown": ("cell.yaml", "simulation.solver_iteratons_gripping", 50),
    "cell-type": ("cell.yaml", "simulation.rate_hz", "fast"),
    "robot-unknown": ("arm/robot.yaml", "cameras.wrist.hfov", 60),
    "robot-type": ("arm/robot.yaml", "limits.velocity", "fast"),
    "scenarios-unknown": ("root/data/scenarios.yaml", "scenarios.ABC.cubes[0].colour", "red"),
    "scenarios-type": ("root/data/scenarios.yaml", "scenarios.random.count", "three"),
    "lighting-unknown": ("root/data/lighting.yaml", "presets.neutral.ambinet", 0.3),
    "lighting-type": ("root/data/lighting.yaml", "presets.neutral.ambient", "bright"),
    "sidecar-unknown": ("img/capture.yaml", "distorsion", [0.0, 0.0]),
    "sidecar-type": ("img/capture.yaml", "K", "identity"),
}


def _command(case: str, tmp_path: Path, project: Path) -> list[Any]:
    """Write the mistaken file of ``case`` and return the command that reads it."""
    rel, key, value = CASES[case]
    path = tmp_path / rel
    kind = case.split("-")[0]
    if kind == "cell":
        doc = _read(data_path("cell.yaml"))
    elif kind == "robot":
        shutil.copytree(data_path("robots", "wx250s"), path.parent)
        doc = _read(path)
    elif kind == "sidecar":
        path.parent.mkdir()
        cv2.imwrite(str(path.with_suffix(".png")), np.zeros((IMAGE_SIZE[1], IMAGE_SIZE[0], 3), np.uint8))
        doc = _sidecar_doc()
    else:
        doc = _read(path)
    if "." in key or "[" in key:
        _set(doc, key, value)
    else:
        doc[key] = value
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "out.png"
    return {
        "cell": ["capture", "--cell", path, "--out", out],
        "robot": ["sort", "--robot", path.parent, "--out", tmp_path / "r.yaml"],
        "scenarios": ["capture", "--scenario", "ABC", "--out", out],
        "lighting": ["capture", "--scenario", "ABC", "--lighting", "neutral", "--out", out],
        "sidecar": ["tune-hsv", path.with_suffix(".png"), "--auto", "--out", tmp_path / "vision.yaml"],
    }[kind]


@pytest.mark.parametrize("case", list(CASES))
def test_a_mistake_in_any_file_is_one_line_naming_file_and_key(case: str, run_cli: Callable[..., Any],
                                                                 tmp_path: Path, project: Path) -> None:
    r = run_cli(*_command(case, tmp_path, project))
    rel, key, _ = CASES[case]
    assert r.exit_code == 2, r.output
    assert r.err.strip().count("\n") == 0 and "Traceback" not in r.output, r.err
    assert f"{tmp_path / rel}: {key}: " in r.err, r.err
    if case.endswith("unknown"):
        assert "unknown key; expected one of: " in r.err, r.err
    else:
        assert f"{key}: expected " in r.err, r.err
    assert not (tmp_path / "out.png").exists() and not (tmp_path / "r.yaml").exists()


def test_the_documented_example_of_an_ignored_key_is_rejected(tmp_path: Path) -> None:
    doc = _set(_read(data_path("cell.yaml")), "simulation.solver_iteratons_gripping", 50)
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as exc:
        load_cell(tmp_path / "cell.yaml")
    assert exc.value.key == "simulation.solver_iteratons_gripping"
    assert "solver_iterations_gripping" in str(exc.value)  # the valid keys are listed


@pytest.mark.parametrize(("key", "value", "problem"), [
    ("table.x", [0.4, 0.1], "low < high"),
    ("table.thickness", "0.02", "expected a number, got '0.02'"),  # a quoted number is a mistake
    ("cube.edge", 0.0001, ">= 0.001"),
    ("pads.pink", {"center": [0.1, 0.2], "size": [0.1, 0.1]}, "pad colour 'pink' is not in colors"),
    ("pads.red.size", [0.1, -0.1], "expected a list of 2 numbers > 0"),
    ("colors.red.rgba", [2.0, 0.0, 0.0, 1.0], "in [0.0, 1.0]"),
    ("simulation.solver_iterations", True, "expected an integer, got True"),
    ("version", 2, "unsupported version 2 (this wsort reads version 1)"),
    ("robot", "wx999", "unknown robot 'wx999'"),
])
def test_cell_checks(tmp_path: Path, key: str, value: Any, problem: str) -> None:
    doc = _set(_read(data_path("cell.yaml")), key, value)
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as exc:
        load_cell(tmp_path / "cell.yaml")
    assert exc.value.key == key and problem in str(exc.value), str(exc.value)


@pytest.mark.parametrize(("key", "value", "problem"), [
    ("scenarios.ABC.cubes[0].color", "pink", "'pink' is not one of the cell's colours: red, green, blue"),
    ("scenarios.ABC.cubes[0].at", "Z", "'Z' is not one of the cell's points: A, B, C, D, E"),
    ("scenarios.ABC.cubes[0].xy", [0.2, 0.0], "give either at"),
    ("scenarios.ABC.mode", "any", "'any' is not one of: all, sequential, random"),
    ("scenarios.ABC.count", 2, "only for mode random"),
    ("scenarios.random.cubes", [], "only for mode all or sequential"),
    ("scenarios.random.colors", ["red", "pink"], "'pink' is not one of the cell's colours"),
    ("scenarios.random.count", 0, ">= 1"),
])
def test_scenario_checks(cell: Cell, tmp_path: Path, key: str, value: Any, problem: str) -> None:
    doc = _set(_read(data_path("scenarios.yaml")), key, value)
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as exc:
        load_scenarios(cell, tmp_path / "s.yaml")
    assert exc.value.key == key and problem in str(exc.value), str(exc.value)


def test_a_cube_at_a_position_instead_of_a_point(cell: Cell, tmp_path: Path) -> None:
    doc = _read(data_path("scenarios.yaml"))
    doc["scenarios"]["ABC"]["cubes"][0] = {"color": "blue", "xy": [0.2, -0.05], "yaw_deg": 30}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(doc))
    c = load_scenarios(cell, tmp_path / "s.yaml")["ABC"].cubes[0]
    assert (c.color, c.x, c.y) == ("blue", 0.2, -0.05) and c.yaw == pytest.approx(np.radians(30))


def test_lighting_checks(tmp_path: Path) -> None:
    doc = _set(_read(data_path("lighting.yaml")), "presets.dim.direction", [0, 0, 0])
    (tmp_path / "l.yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match=r"presets\.dim\.direction: expected a direction"):
        lighting_names(tmp_path / "l.yaml")


def test_a_sidecar_of_another_image_size_is_refused(tmp_path: Path) -> None:
    png = tmp_path / "c.png"
    cv2.imwrite(str(png), np.zeros((IMAGE_SIZE[1], IMAGE_SIZE[0], 3), np.uint8))
    doc = _sidecar_doc()
    png.with_suffix(".yaml").write_text(yaml.safe_dump(doc))
    frame = load_frame(png)
    assert frame.lighting == "neutral" and frame.T_camera_to_base is not None and frame.q is not None
    doc["size"] = [640, 480]
    png.with_suffix(".yaml").write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match=r"c\.yaml: size: \[640, 480\] is not the size of c\.png \(64 x 48 px\)"):
        load_frame(png)


# ----------------------------------------------------------------- unknown names: the CLI names the option


def test_library_errors_name_the_file_never_an_option(cell: Cell) -> None:
    for call, source in ((lambda: get_scenario(cell, "XYZ"), "scenarios.yaml"),
                         (lambda: load_lighting("neon"), "lighting.yaml"),
                         (lambda: load_robot("nobody"), "robots")):
        with pytest.raises(UnknownNameError) as exc:
            call()
        assert source in str(exc.value) and "known: " in str(exc.value) and "--" not in str(exc.value)
    with pytest.raises(ArgumentError) as limits:
        cell.with_limits(velocity=[1.0, 2.0])
    assert limits.value.argument == "velocity" and "--" not in str(limits.value)


@pytest.mark.parametrize(("args", "start", "needles"), [
    (["capture", "--scenario", "XYZ"], "--scenario: ", ("scenarios.yaml", "'XYZ'", "ABC, BCD, E, random")),
    (["capture", "--lighting", "neon"], "--lighting: ", ("lighting.yaml", "'neon'", "neutral, warm, cold, dim")),
    (["capture", "--robot", "nobody"], "--robot: ", ("robots", "'nobody'", "wx250s")),
    (["sort", "--vmax", "1,2"], "--vmax: ", ("velocity limits", "6")),
    (["capture", "--out", "x.jpg"], "--out: ", ("expected a .png path", "x.jpg")),
])
def test_the_cli_names_the_option_of_an_unknown_name(run_cli: Callable[..., Any], tmp_path: Path, args: list[str],
                                                     start: str, needles: tuple[str, ...]) -> None:
    default_out = ["--out", tmp_path / ("x.png" if args[0] == "capture" else "r.yaml")]
    r = run_cli(*args, *([] if "--out" in args else default_out))
    assert r.exit_code == 2 and r.err.strip().count("\n") == 0, r.output
    assert r.err.startswith(f"error: {start}") and all(n in r.err for n in needles), r.err


# ------------------------------------------------------------- random documents: only ever a ConfigError

_scalars = st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True) | st.text(max_size=8)
_keys = st.text(max_size=12) | st.integers(-3, 3)
_values = st.recursive(_scalars, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(_keys, inner, max_size=4),
                       max_leaves=12)


def _mutate(data: st.DataObject, doc: Any) -> Any:
    """``doc`` with one node, reached by random steps, replaced, deleted, or given a new key."""
    doc = copy.deepcopy(doc)
    node, depth = doc, data.draw(st.integers(0, 5))
    for _ in range(depth):
        keys = list(node) if isinstance(node, dict) else list(range(len(node))) if isinstance(node, list) else []
        if not keys:
            break
        key = data.draw(st.sampled_from(keys))
        if not isinstance(node[key], (dict, list)) or not node[key]:
            break
        node = node[key]
    action = data.draw(st.sampled_from(["replace", "delete", "add"]))
    if isinstance(node, dict) and node:
        key = data.draw(st.sampled_from(list(node)))
        if action == "delete":
            del node[key]
        elif action == "add":
            node[data.draw(_keys)] = data.draw(_values)
        else:
            node[key] = data.draw(_values)
    elif isinstance(node, list) and node:
        i = data.draw(st.integers(0, len(node) - 1))
        if action == "delete":
            del node[i]
        else:
            node[i] = data.draw(_values)
    else:
        return data.draw(_values)
    return doc


@pytest.fixture(scope="module")
def scratch() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="wsort-fuzz-") as d:
        folder = Path(d)
        shutil.copytree(data_path("robots", "wx250s"), folder / "arm")
        cv2.imwrite(str(folder / "c.png"), np.zeros((IMAGE_SIZE[1], IMAGE_SIZE[0], 3), np.uint8))
        yield folder


def _loaders(cell: Cell, scratch: Path) -> dict[str, tuple[Any, Path, Callable[[], Any]]]:
    """Per file kind: a valid document, where a loader reads it, and the loader."""
    unc_robot = load_robot.__wrapped__  # type: ignore[attr-defined]  # the cache would hide a rewritten file

    def lighting() -> Any:
        names = lighting_names(scratch / "lighting.yaml")
        return load_lighting(names[0], scratch / "lighting.yaml")

    return {
        "cell": (_read(data_path("cell.yaml")), scratch / "cell.yaml", lambda: load_cell(scratch / "cell.yaml")),
        "scenarios": (_read(data_path("scenarios.yaml")), scratch / "scenarios.yaml",
                      lambda: load_scenarios(cell, scratch / "scenarios.yaml")),
        "lighting": (_read(data_path("lighting.yaml")), scratch / "lighting.yaml", lighting),
        "sidecar": (_sidecar_doc(), scratch / "c.yaml", lambda: load_frame(scratch / "c.png")),
        "robot": (_read(data_path("robots", "wx250s", "robot.yaml")), scratch / "arm" / "robot.yaml",
                  lambda: unc_robot(scratch / "arm")),
    }


@pytest.mark.parametrize("kind", ["cell", "scenarios", "lighting", "sidecar", "robot"])
@settings(derandomize=True, max_examples=60, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_random_documents_fail_only_with_a_config_error(cell: Cell, scratch: Path, kind: str,
                                                        data: st.DataObject) -> None:
    valid, path, load = _loaders(cell, scratch)[kind]
    doc = _mutate(data, valid) if data.draw(st.booleans()) else data.draw(st.dictionaries(_keys, _values, max_size=5))
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    try:
        load()
    except ConfigError as exc:
        assert str(exc).startswith(f"{path}") and "\n" not in str(exc), str(exc)


def test_the_valid_files_still_load(cell: Cell, scratch: Path) -> None:
    for kind, (valid, path, load) in _loaders(cell, scratch).items():
        path.write_text(yaml.safe_dump(valid, sort_keys=False))
        assert load() is not None, kind
