"""Issue 16: bad input refused with one line and exit 2, outputs that never lose or overwrite anything."""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from wsort.config import Cell, atomic_write_text
from wsort.errors import InputError


def one_line_exit_2(r, *needles: str) -> None:
    assert r.exit_code == 2, r.output
    assert r.err.strip().count("\n") == 0 and "Traceback" not in r.output, r.err
    for n in needles:
        assert n in r.err, (n, r.err)


@pytest.fixture(scope="module")
def capture_png(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A neutral ABC capture with its sidecar, as `wsort capture` writes it."""
    from wsort.config import load_cell
    from wsort.sim.capture import capture_sim

    png = tmp_path_factory.mktemp("rel") / "abc.png"
    capture_sim(load_cell()).save(png)
    return png


def _copy_capture(src: Path, folder: Path, name: str = "in.png") -> Path:
    dst = folder / name
    shutil.copy(src, dst)
    shutil.copy(src.with_suffix(".yaml"), dst.with_suffix(".yaml"))
    return dst


# ---------------------------------------------------------------------------------------------- atomic writes
def test_atomic_write_refuses_folders_and_special_files(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="special file"):
        atomic_write_text(fifo, "x")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # still a FIFO, not replaced by a regular file
    with pytest.raises(InputError, match="is a folder"):
        atomic_write_text(tmp_path, "x")


def test_atomic_write_goes_through_symlinks(tmp_path: Path) -> None:
    real = tmp_path / "real.yaml"
    real.write_text("old")
    link = tmp_path / "link.yaml"
    link.symlink_to(real)
    atomic_write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_atomic_write_keeps_modes_and_fsyncs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    synced: list[int] = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real_fsync(fd)))
    old = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "new.yaml", "x")
        existing = tmp_path / "shared.yaml"
        existing.write_text("old")
        existing.chmod(0o640)
        atomic_write_text(existing, "y")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "new.yaml").st_mode) == 0o644  # what the umask gives, not 0600
    assert stat.S_IMODE(os.stat(existing).st_mode) == 0o640 and existing.read_text() == "y"
    assert len(synced) == 4  # the file and its folder, twice
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temp file left


# ------------------------------------------------------------------------------- outputs vs inputs, up front
def test_outputs_never_overwrite_inputs_of_the_same_run(run_cli, capture_png: Path, tmp_path: Path) -> None:
    img = _copy_capture(capture_png, tmp_path)
    before = img.read_bytes()
    vision = tmp_path / "v.yaml"
    shutil.copy(Path(__file__).parents[1] / "calib" / "vision.yaml", vision)
    vtext = vision.read_text()
    cases = [
        (["detect", img, "--vision", vision, "--out", img], "--out"),
        (["detect", img, "--vision", vision, "--annotate", img], "--annotate"),
        (["detect", img, "--vision", vision, "--out", vision], "--out"),
        (["detect", img, "--vision", vision, "--out", img.with_suffix(".yaml")], "sidecar"),
        (["tune-hsv", img, "--preview", img, "--out", vision], "--preview"),
        (["sort", "--vision", vision, "--out", vision], "--vision"),
        (["sort", "--log", tmp_path / "r.yaml", "--out", tmp_path / "r.yaml"], "--out"),
        (["calibrate", "--vision", vision, "--out", vision], "--vision"),
    ]
    for args, needle in cases:
        one_line_exit_2(run_cli(*args), needle)
    assert img.read_bytes() == before and vision.read_text() == vtext
    assert not (tmp_path / "r.yaml").exists()


def test_capture_sidecar_does_not_replace_another_yaml(run_cli, tmp_path: Path) -> None:
    other = tmp_path / "vision.yaml"
    other.write_text("version: 1\n")
    one_line_exit_2(run_cli("capture", "--out", tmp_path / "vision.png"), "sidecar")
    assert other.read_text() == "version: 1\n" and not (tmp_path / "vision.png").exists()


def test_output_paths_are_checked_before_any_work(run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import wsort.calibration as calibration
    import wsort.sim.episode as episode

    def no_work(*_a: object, **_k: object) -> None:
        raise AssertionError("work started before the outputs were checked")

    monkeypatch.setattr(episode, "run_sort", no_work)
    monkeypatch.setattr(calibration, "run_calibration", no_work)
    (tmp_path / "dir").mkdir()
    for args, needle in ((["sort", "--scenario", "all", "--out", "/proc/r.yaml"], "/proc"),
                         (["sort", "--out", tmp_path / "dir"], "folder"),
                         (["sort", "--log", tmp_path / "nodir" / "j.csv"], "--log"),
                         (["sort", "--out", "/dev/null"], "special file"),
                         (["calibrate", "--out", tmp_path / "dir"], "folder"),
                         (["capture", "--out", tmp_path / "nodir" / "c.png"], "--out"),
                         (["detect", "--capture", "--out", tmp_path / "dir"], "folder"),
                         (["tune-hsv", "--color", "red", "--smin", "90", "--out", tmp_path / "dir"], "folder")):
        one_line_exit_2(run_cli(*args), needle)
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


# ------------------------------------------------------------------------------------------ bad input refused
def test_non_utf8_file_names_do_not_crash_opencv(run_cli, capture_png: Path, tmp_path: Path) -> None:
    name = os.fsdecode(b"caf\xe9.png")
    img = _copy_capture(capture_png, tmp_path, name)
    r = run_cli("detect", img, "--out", tmp_path / "d.yaml")
    assert r.exit_code == 0 and "3 cube(s)" in r.out, r.output
    r = run_cli("tune-hsv", img, "--auto", "--out", tmp_path / "v.yaml")
    assert r.exit_code == 0, r.output
    r = run_cli("capture", "--camera", img, "--out", tmp_path / "c.png")
    assert r.exit_code == 0, r.output
    video = tmp_path / os.fsdecode(b"v\xe9.avi")
    video.write_bytes(b"not a video")
    one_line_exit_2(run_cli("capture", "--camera", video, "--out", tmp_path / "c2.png"), "--camera")


def test_grayscale_and_huge_images_are_refused(run_cli, tmp_path: Path) -> None:
    import cv2

    gray, huge = tmp_path / "gray.png", tmp_path / "huge.png"
    cv2.imwrite(str(gray), np.full((480, 640), 128, np.uint8))
    cv2.imwrite(str(huge), np.zeros((8, 5000, 3), np.uint8))
    one_line_exit_2(run_cli("detect", gray, "--out", tmp_path / "d.yaml"), "gray.png", "grayscale")
    one_line_exit_2(run_cli("detect", huge, "--out", tmp_path / "d.yaml"), "huge.png", "5000x8")


@pytest.mark.parametrize("args", [
    ["capture", "--seed", "-1"], ["capture", "--seed", str(2**31)], ["capture", "--seed", str(2**64)],
    ["sort", "--seed", "-1"], ["detect", "--capture", "--seed", "-1"], ["calibrate", "--seed", str(2**31)],
])
def test_seeds_are_0_to_2_31_minus_1_everywhere(run_cli, tmp_path: Path, args: list[str]) -> None:
    one_line_exit_2(run_cli(*args, "--out", tmp_path / "o.png"), "--seed")


@pytest.mark.parametrize(("args", "needle"), [
    (["capture", "--distortion", "nan,0"], "--distortion"),
    (["capture", "--distortion", "inf,0"], "--distortion"),
    (["capture", "--noise", "inf"], "--noise"),
    (["capture", "--noise", "nan"], "--noise"),
    (["capture", "--cubes", "5", "--scenario", "ABC"], "--cubes"),
    (["sort", "--cubes", "5", "--scenario", "ABC"], "--cubes"),
    (["sort", "--vmax", "100", "--amax", "1000"], "waist"),
    (["sort", "--amax", "1000"], "--amax"),
    (["sort", "--fault", "gremlin"], "--fault"),
])
def test_silently_accepted_inputs_are_refused(run_cli, tmp_path: Path, args: list[str], needle: str) -> None:
    out = tmp_path / ("o.png" if args[0] == "capture" else "o.yaml")
    one_line_exit_2(run_cli(*args, "--out", out), needle)
    assert not out.exists()


def test_camera_errors_are_one_line_without_opencv_warnings(tmp_path: Path) -> None:
    exe = Path(sys.executable).with_name("wsort")
    r = subprocess.run([str(exe), "capture", "--camera", "7", "--out", str(tmp_path / "c.png")],
                       capture_output=True, text=True, timeout=60, env={**os.environ, "NO_COLOR": "1"})
    assert r.returncode == 2, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "WARN" not in r.stderr and "--camera" in r.stderr, r.stderr


# ---------------------------------------------------------------------------------------- bad calibrations
def _calibration_doc() -> dict:
    from wsort.resources import calib_path

    return yaml.safe_load(calib_path("calibration.yaml").read_text())


@pytest.mark.parametrize("params", [
    [[0.0] * 3] * 3,  # zero
    [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]],  # singular
    [[0.0, -0.0005, 0.3], [-0.0005, 0.0, 0.1], [0.01, 0.0, -1.0]],  # its horizon crosses the image
    [["nan", 0, 0], [0, 1, 0], [0, 0, 1]],
])
def test_bad_homographies_are_refused_on_load(run_cli, capture_png: Path, tmp_path: Path, params: list) -> None:
    doc = _calibration_doc()
    doc["params"] = [[float(v) for v in row] for row in params]
    bad = tmp_path / "cal.yaml"
    bad.write_text(yaml.safe_dump(doc))
    r = run_cli("detect", capture_png, "--calib", bad, "--out", tmp_path / "d.yaml", "--json")
    one_line_exit_2(r, "cal.yaml", "params")


@pytest.mark.parametrize(("change", "key"), [("pose", "capture_pose.q"), ("robot", "robot")])
def test_detect_refuses_a_calibration_made_elsewhere(run_cli, capture_png: Path, tmp_path: Path, change: str,
                                                     key: str) -> None:
    doc = _calibration_doc()
    if change == "pose":
        doc["capture_pose"]["q"][0] += 0.1
    else:
        doc["robot"] = "some_other_arm"
    bad = tmp_path / "cal.yaml"
    bad.write_text(yaml.safe_dump(doc))
    one_line_exit_2(run_cli("detect", capture_png, "--calib", bad, "--out", tmp_path / "d.yaml"), key)
    one_line_exit_2(run_cli("detect", "--capture", "--calib", bad, "--out", tmp_path / "d.yaml"), key)
    good = run_cli("detect", capture_png, "--calib", _calib_default(), "--out", tmp_path / "d.yaml")
    assert good.exit_code == 0, good.output


def _calib_default() -> Path:
    from wsort.resources import calib_path

    return calib_path("calibration.yaml")


# --------------------------------------------------------------------------------------------- smaller ones
def test_yaw_is_printed_and_saved_in_0_to_90() -> None:
    from wsort.cli.vision import yaw_mod_90
    from wsort.vision import Detection
    from wsort.vision.detections_io import detection_to_dict

    assert yaw_mod_90(89.97, 1) == 0.0 and yaw_mod_90(45.04, 1) == 45.0
    assert detection_to_dict(Detection("red", 1.0, 2.0, 3.0, 89.999))["yaw_deg"] == 0.0


def test_tune_hsv_without_calib_starts_from_the_shipped_file_and_creates_the_folder(
        run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    r = run_cli("tune-hsv", "--color", "red", "--smin", "90")  # an existing colour: only its S floor changes
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load((tmp_path / "calib" / "vision.yaml").read_text())
    shipped = yaml.safe_load((Path(__file__).parents[1] / "calib" / "vision.yaml").read_text())
    assert list(doc["colors"]) == list(shipped["colors"]) and {"red", "green", "blue"} <= set(doc["colors"])
    assert doc["colors"]["red"]["smin"] == 90


def test_calibrate_names_the_vision_file_it_used(run_cli, tmp_path: Path) -> None:
    blind = tmp_path / "blind.yaml"
    doc = yaml.safe_load((Path(__file__).parents[1] / "calib" / "vision.yaml").read_text())
    doc["colors"] = {"red": {"hmin_deg": 180.0, "hmax_deg": 200.0, "smin": 100, "smax": 255, "vmin": 40, "vmax": 255}}
    blind.write_text(yaml.safe_dump(doc))
    r = run_cli("calibrate", "--vision", blind, "--out", tmp_path / "cal.yaml")
    assert r.exit_code == 2 and "blind.yaml" in r.err and "calib/vision.yaml" not in r.err, r.err
    assert not (tmp_path / "cal.yaml").exists()


def test_version(run_cli) -> None:
    from wsort import __version__

    r = run_cli("--version")
    assert r.exit_code == 0 and r.out.strip() == f"wsort {__version__}"


def test_readme_calibrate_demo_without_undistortion_writes_elsewhere() -> None:
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    lines = [ln for ln in readme.splitlines() if "wsort calibrate" in ln and "--no-undistort" in ln]
    assert lines and all("--out" in ln for ln in lines), lines


# ---------------------------------------------------------------------------------- the loop: what it reports
def test_a_colour_without_a_pad_is_skipped_and_reported(run_cli, tmp_path: Path) -> None:
    # a vision file whose green is called orange (overlapping hue ranges are refused, so a hand-added colour
    # that catches a cube is a renamed one): the green cube is seen as orange, which has no pad
    doc = yaml.safe_load((Path(__file__).parents[1] / "calib" / "vision.yaml").read_text())
    doc["colors"] = {("orange" if k == "green" else k): v for k, v in doc["colors"].items()}
    vision = tmp_path / "o.yaml"
    vision.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "r.yaml"
    r = run_cli("sort", "--scenario", "ABC", "--vision", vision, "--out", out)
    assert r.exit_code == 1, r.output  # not every cube sorted, no crash
    assert "Traceback" not in r.output
    doc = yaml.safe_load(out.read_text())
    assert any("no pad for the colour 'orange'" in s for s in doc["skipped"]), doc["skipped"]
    fates = {c["color"]: c["fate"] for c in doc["cubes"]}
    # (the loop skipped an "orange" cube; scoring's green cube has no skip of its own colour to join)
    assert fates["red"] == "sorted" and fates["blue"] == "sorted" and fates["green"] != "sorted"


def test_cubes_mapped_outside_the_area_are_listed_as_skipped(run_cli, tmp_path: Path) -> None:
    doc = _calibration_doc()
    H = np.array(doc["params"])
    H[0] += 0.5 * H[2]  # every detection lands 50 cm further in x: outside the recognition area
    doc["params"] = H.tolist()
    cal, out = tmp_path / "cal.yaml", tmp_path / "r.yaml"
    cal.write_text(yaml.safe_dump(doc))
    r = run_cli("sort", "--scenario", "random", "--cubes", "2", "--seed", "1", "--calib", cal, "--out", out)
    assert r.exit_code == 1, r.output
    res = yaml.safe_load(out.read_text())
    assert len(res["skipped"]) == 2 and all("outside the recognition area" in s for s in res["skipped"])
    assert [c["fate"] for c in res["cubes"]] == ["skipped", "skipped"], res["cubes"]
    assert all("outside the recognition area" in c["detail"] for c in res["cubes"])
    assert res["task_time_s"] == 0.0 and res["lower_bound_s"] == 0.0  # nothing moved: both over the same span


def test_the_lower_bound_ends_at_the_last_release(cell: Cell) -> None:
    """Stops after the last release (failed grasps on a cube then skipped) are outside task_time_s: not counted."""
    from wsort.sort.controller import SortController, SortOutcome

    q = [np.zeros(6), np.full(6, 0.5), np.full(6, 1.0), np.full(6, 2.0), np.full(6, 2.5)]
    ctl = SortController.__new__(SortController)
    ctl.cell = cell
    ctl.outcome = SortOutcome(stops=q, actuations=4, last_release_t=5.0, span_stops=3, span_actuations=2)
    from wsort.motion.limits import lower_bound

    v, a = np.asarray(cell.limits.velocity), np.asarray(cell.limits.acceleration)
    expected = lower_bound(q[0], q[1], v, a) + lower_bound(q[1], q[2], v, a) + 2 * cell.tool.actuation_time
    assert ctl.lower_bound_s() == pytest.approx(expected)


def test_the_contact_audit_reports_cubes_pushed_by_the_held_cube(cell: Cell, monkeypatch: pytest.MonkeyPatch) -> None:
    from wsort.config import get_scenario
    from wsort.sim import SimWorld
    from wsort.sim._pybullet import p
    from wsort.sim.scoring import ContactAudit

    with SimWorld(cell, "neutral", get_scenario(cell, "ABC")) as world:
        audit = ContactAudit(world)
        for _ in range(10):
            world.step()
            audit()
        assert audit.summary == []
        a = next(c for c in world.cubes if c.color == "blue")  # at A (0.17, 0.10); red is at B (0.27, 0.10)
        finger = next(iter(world.tool.links))
        real = world.robot_contacts
        monkeypatch.setattr(world, "robot_contacts", lambda: [*real(), (finger, world.body_name(a.body), 1.0)])
        world.move_cube(a, 0.24, 0.10)
        p.resetBaseVelocity(a.body, [1.0, 0, 0], [0, 0, 0], physicsClientId=world.client)
        for _ in range(240):
            world.step()
            audit()
    text = " ".join(audit.summary)
    assert "(held) touched cube:" in text and "pushed" in text, audit.summary
