"""The browser tuner without a browser: validation, analysis, sampling, the HTTP API and its defences.

The page itself, in headless Chromium, is tests/test_tuner_browser.py.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from tests.tuner_helpers import call, matches_truth, running_tuner, truth_pixels, write_capture
from wsort.config import Cell
from wsort.errors import ConfigError, InputError
from wsort.tuner.analysis import analyze
from wsort.tuner.models import config_out
from wsort.tuner.sampling import read_pixel, sample_color
from wsort.vision import (
    ColorRange,
    VisionConfig,
    auto_tune,
    canonical_hues,
    detect,
    load_vision,
    roi_from_frame,
    save_vision,
    vision_problem,
)

MALFORMED_REQUESTS = 1000


@pytest.fixture(scope="module")
def scene(tmp_path_factory: pytest.TempPathFactory, cell: Cell):
    folder = tmp_path_factory.mktemp("tuner")
    png, frame = write_capture(folder, cell)
    return png, frame, truth_pixels(frame, cell)


@pytest.fixture(scope="module")
def tuned(scene, cell: Cell) -> VisionConfig:
    _, frame, _ = scene
    cfg, _ = auto_tune(frame.image, roi_from_frame(frame, cell), canonical_hues=canonical_hues(cell.colors))
    return cfg


# ------------------------------------------------------------------------------------------- validation


def test_overlap_and_empty_ranges_are_refused_on_save(tmp_path: Path, tuned: VisionConfig) -> None:
    path = tmp_path / "v.yaml"
    assert vision_problem(tuned) is None  # auto-tuned ranges never overlap
    bad = tuned.with_color("green", dataclasses.replace(tuned.colors["green"], hmin_deg=0.0))  # reaches into red
    with pytest.raises(ConfigError, match=r"colors\.green: overlaps colors\.red \(hue "):
        save_vision(bad, path)
    empty = tuned.with_color("blue", dataclasses.replace(tuned.colors["blue"], hmin_deg=230.0, hmax_deg=230.0))
    with pytest.raises(ConfigError, match=r"colors\.blue: the hue range 230-230 deg is empty"):
        save_vision(empty, path)
    between = tuned.with_color("blue", dataclasses.replace(tuned.colors["blue"], hmin_deg=231.0, hmax_deg=231.9))  # levels at 230.6, 232.0
    with pytest.raises(ConfigError, match="holds no hue level"):
        save_vision(between, path)
    assert not path.exists()
    # S or V apart: the boxes share no pixel, so the same hues are allowed
    dark = dataclasses.replace(tuned.colors["red"], vmin=0, vmax=30)
    ok = VisionConfig(tuned.roi, {"red": dataclasses.replace(tuned.colors["red"], vmin=40), "dark_red": dark})
    save_vision(ok, path)
    assert list(load_vision(path).colors) == ["red", "dark_red"]


def test_cli_refuses_an_overlap_with_one_line(run_cli, tmp_path: Path, tuned: VisionConfig) -> None:
    path = tmp_path / "v.yaml"
    save_vision(tuned, path)
    before = path.read_bytes()
    r = run_cli("tune-hsv", "--color", "green", "--hmin", "0", "--out", path)
    assert r.exit_code == 2, r.output
    assert len(r.err.strip().splitlines()) == 1 and "Traceback" not in r.output
    assert f"{path}: colors.green: overlaps colors.red" in r.err
    assert path.read_bytes() == before


# ------------------------------------------------------------------------------------------- analysis, sampling


def test_analysis_counts_what_detect_finds_and_says_why_a_blob_was_rejected(scene, tuned: VisionConfig) -> None:
    _, frame, truth = scene
    res = analyze(frame.image, tuned)
    assert matches_truth(list(res.detections), truth)
    assert {c.name: c.cubes for c in res.counts} == {"red": 2, "green": 2, "blue": 2}
    for c in res.counts:
        assert c.pixels == int(res.masks[c.name].sum()) > 0
    assert all(b.reason is None and b.cubes == 1 for b in res.blobs) and len(res.blobs) == 6
    assert res.problem is None
    # the whole image: the pads are blobs too, and each says why it is not a cube
    h, w = frame.image.shape[:2]
    wide = analyze(frame.image, tuned.with_roi((0, 0, w, h)))
    rejected = [b for b in wide.blobs if b.reason is not None]
    assert rejected and all("touching" in b.reason or "area" in b.reason for b in rejected), rejected
    assert len(wide.detections) == len(truth)
    # a cube area 4x too large (a camera moved closer, say): every top face is refused for its area
    large = dataclasses.replace(tuned, cube=dataclasses.replace(tuned.cube, area_px=tuned.cube.area_px * 4))
    res_large = analyze(frame.image, large)
    assert not res_large.detections and len(res_large.blobs) == 6
    assert all(b.reason and re.fullmatch(r"area \d+ px below 0.6 x the cube's 4\d{3} px", b.reason)
               for b in res_large.blobs), res_large.blobs


def test_a_colour_sampled_from_one_cube_detects_every_cube_of_it(scene, cell: Cell) -> None:
    _, frame, truth = scene
    cfg = VisionConfig(roi_from_frame(frame, cell), {})
    hues = canonical_hues(cell.colors)
    for color in ("red", "green", "blue"):
        _, u, v = next(t for t in truth if t[0] == color)
        s = sample_color(frame.image, cfg, int(round(u)), int(round(v)), hues)
        assert s.name == color and not s.replaces and not s.warnings
        cfg = cfg.with_color(s.name, s.range)
    assert vision_problem(cfg) is None
    assert matches_truth(detect(frame.image, cfg), truth)
    # sampling a cube of a known colour re-tunes it
    _, u, v = next(t for t in truth if t[0] == "green")
    again = sample_color(frame.image, cfg, int(round(u)), int(round(v)), hues)
    assert again.name == "green" and again.replaces
    p = read_pixel(frame.image, int(round(u)), int(round(v)))
    assert cfg.colors["green"].contains_hue(p.hue_deg) and p.s > 100
    with pytest.raises(InputError, match="outside the 640x480 image"):
        read_pixel(frame.image, 640, 0)


def test_a_grey_pixel_is_sampled_with_a_warning(scene, cell: Cell) -> None:
    _, frame, _ = scene
    x, y, _, _ = roi_from_frame(frame, cell)
    s = sample_color(frame.image, VisionConfig((x, y, 200, 200), {}), x + 2, y + 2, canonical_hues(cell.colors))
    assert any("close to the table" in w for w in s.warnings)


# ------------------------------------------------------------------------------------------- HTTP API


def test_api_state_analyze_pixel_sample_auto_save(scene, tmp_path: Path, tuned: VisionConfig) -> None:
    png, frame, truth = scene
    out = tmp_path / "vision.yaml"
    with running_tuner(out=out, image=png) as srv:
        assert srv.url.startswith("http://127.0.0.1:")
        status, st = call(srv.url + "api/state")
        assert status == 200 and st["out"] == str(out) and (st["width"], st["height"]) == (640, 480)
        assert st["config"]["colors"] == [] and not st["live"]
        status, a = call(srv.url + "api/auto", {"config": st["config"]})
        assert status == 200 and a["ok"] and [c["name"] for c in a["config"]["colors"]] == ["red", "green", "blue"]
        cfg = a["config"]
        status, an = call(srv.url + "api/analyze", {"config": cfg})
        assert status == 200 and an["frame"].startswith("data:image/png;base64,") and an["problem"] is None
        assert sum(c["cubes"] for c in an["counts"]) == len(truth)
        status, an2 = call(srv.url + "api/analyze", {"config": cfg, "have_seq": an["seq"]})
        assert "frame" not in an2  # the page has it already
        _, u, v = truth[0]
        status, px = call(f"{srv.url}api/pixel?x={int(u)}&y={int(v)}")
        assert status == 200 and px["s"] > 100
        status, s = call(srv.url + "api/sample", {"config": cfg, "x": int(u), "y": int(v)})
        assert status == 200 and s["replaces"]
        # a refused save is an answer with the command line's line, and writes nothing
        bad = config_out(load_cfg(cfg).with_color("green", ColorRange(0.0, 140.0)))
        status, r = call(srv.url + "api/save", {"config": bad})
        assert status == 200 and not r["ok"] and r["error"].startswith(f"{out}: colors.green: overlaps colors.red")
        assert not out.exists()
        status, r = call(srv.url + "api/save", {"config": cfg})
        assert status == 200 and r["ok"] and r["path"] == str(out)
        assert matches_truth(detect(frame.image, load_vision(out)), truth)
        assert "tuned in the browser" in out.read_text()


def load_cfg(page_cfg: dict) -> VisionConfig:
    from wsort.tuner.models import ConfigIn

    return ConfigIn.model_validate(page_cfg).to_vision()


def test_the_page_writes_only_the_out_file(scene, tmp_path: Path, tuned: VisionConfig) -> None:
    png, _, _ = scene
    out, elsewhere = tmp_path / "vision.yaml", tmp_path / "evil.yaml"
    with running_tuner(out=out, image=png) as srv:
        for extra in ({"path": str(elsewhere)}, {"out": str(elsewhere)}):
            status, r = call(srv.url + "api/save", {"config": config_out(tuned), **extra})
            assert status == 422 and "Extra inputs" in r["error"], r
        status, _ = call(srv.url + f"api/save?out={elsewhere}", {"config": config_out(tuned)})
        assert status == 200
    assert out.exists() and not elsewhere.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vision.yaml"]


def test_the_page_loads_nothing_from_outside(scene, tmp_path: Path) -> None:
    import urllib.request

    png, _, _ = scene
    with running_tuner(out=tmp_path / "v.yaml", image=png) as srv:
        for path in ("", "static/tuner.js", "static/tuner.css"):
            with urllib.request.urlopen(srv.url + path, timeout=10) as r:
                body = r.read().decode()
                assert r.status == 200 and "://" not in body and "@import" not in body, path
                csp = r.headers["Content-Security-Policy"]
                assert "default-src 'none'" in csp and "script-src 'self'" in csp
        assert call(srv.url + "static/../../pyproject.toml")[0] == 404
        assert call(srv.url + "static/app.py")[0] == 404


def test_the_guard_refuses_foreign_hosts_origins_types_and_large_bodies(scene, tmp_path: Path) -> None:
    png, _, _ = scene
    with running_tuner(out=tmp_path / "v.yaml", image=png) as srv:
        assert call(srv.url + "api/state", headers={"Host": "evil.example:80"})[0] == 421
        assert call(srv.url + "api/state", headers={"Host": "localhost:9000"})[0] == 200  # an SSH-forwarded port
        assert call(srv.url + "api/state", headers={"Origin": "http://evil.example"})[0] == 403
        assert call(srv.url + "api/save", {"config": {}}, headers={"Content-Type": "text/plain"})[0] == 415
        assert call(srv.url + "api/analyze", {"pad": "x" * 70_000})[0] == 413
        status, r = call(srv.url + "api/pixel?x=1&y=100000")
        assert status == 400 and "outside the 640x480 image" in r["error"]
        status, r = call(srv.url + "api/analyze", {"config": {"roi": [0, 0, 10, 10], "colors": []}})
        assert status == 422 and r["error"].startswith("config.cube: Field required")


def _raw(port: int, payload: bytes) -> int:
    """Send raw bytes, return the HTTP status of the answer (0: closed without one)."""
    with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):
            s.sendall(payload)
        data = b""
        try:
            while b"\r\n" not in data:
                chunk = s.recv(4096)
                if not chunk:
                    break
                data += chunk
        except ConnectionResetError:
            pass
    m = re.match(rb"HTTP/1\.[01] (\d{3})", data)
    return int(m.group(1)) if m else 0


def _bad_requests(port: int) -> list[bytes]:
    """Ten kinds of malformed or oversized request."""
    host = f"Host: 127.0.0.1:{port}\r\nConnection: close\r\n".encode()
    post = b"POST /api/analyze HTTP/1.1\r\n" + host + b"Content-Type: application/json\r\n"
    return [
        b"\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03" + bytes(range(64)) + b"\r\n\r\n",  # TLS hello, garbage
        b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX: " + b"a" * 20_000 + b"\r\n\r\n",  # headers over the limit
        b"BREW /pot HTCPCP/1.0\r\n\r\n",  # not HTTP
        post + b"Content-Length: 1000000000\r\n\r\n{",  # announces 1 GB
        post + b"Transfer-Encoding: chunked\r\n\r\n" + b"11170\r\n" + b"x" * 70_000 + b"\r\n0\r\n\r\n",  # 70 KB chunked
        post + b"Content-Length: 9\r\n\r\n{not json",
        post + b'Content-Length: 27\r\n\r\n{"config": {"roi": "east"}}',
        post + b"Content-Length: nine\r\n\r\n",
        b"GET /static/../../../../etc/passwd HTTP/1.1\r\n" + host + b"\r\n",
        b"GET /api/pixel?x=-1&y=%ff HTTP/1.1\r\n" + host + b"\r\n",
    ]


def test_the_server_survives_a_thousand_malformed_requests(scene, tmp_path: Path) -> None:
    png, _, _ = scene
    with running_tuner(out=tmp_path / "v.yaml", image=png) as srv:
        port = int(srv.url.rsplit(":", 1)[1].strip("/"))
        kinds = _bad_requests(port)
        statuses: dict[int, int] = {}
        t0 = time.monotonic()
        for i in range(MALFORMED_REQUESTS):  # bounded, loopback only
            st = _raw(port, kinds[i % len(kinds)])
            statuses[st] = statuses.get(st, 0) + 1
        elapsed = time.monotonic() - t0
        print(f"{MALFORMED_REQUESTS} malformed requests in {elapsed:.1f} s: {dict(sorted(statuses.items()))}")
        assert all(400 <= st < 500 for st in statuses), statuses
        assert call(srv.url + "api/state")[0] == 200
        assert _raw(port, f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n".encode()) == 200


# ------------------------------------------------------------------------------------------- sources, command line


def test_a_video_file_plays_as_a_live_camera(scene, tmp_path: Path) -> None:
    _, frame, _ = scene
    video = tmp_path / "cam.avi"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (640, 480))
    for k in range(3):
        writer.write(cv2.cvtColor(np.roll(frame.image, 20 * k, axis=1), cv2.COLOR_RGB2BGR))
    writer.release()
    with running_tuner(out=tmp_path / "v.yaml", camera=str(video)) as srv:
        status, st = call(srv.url + "api/state")
        assert status == 200 and st["live"] and "looped" in st["source"]
        seqs = []
        for _ in range(50):
            status, an = call(srv.url + "api/analyze", {"config": st["config"]})
            seqs.append(an["seq"])
            if len(set(seqs)) >= 3:
                break
            time.sleep(0.05)
        assert len(set(seqs)) >= 3 and an["frame"].startswith("data:image/jpeg"), seqs


def test_a_simulated_capture_as_the_source(tmp_path: Path, cell: Cell) -> None:
    from wsort.tuner import CaptureSpec

    spec = CaptureSpec(scenario="random", seed=0, lighting="warm", cubes=6)
    with running_tuner(out=tmp_path / "v.yaml", capture=spec) as srv:
        status, st = call(srv.url + "api/state")
        assert status == 200 and st["source"] == "simulated capture: scenario random, seed 0, warm light"
        assert tuple(st["config"]["roi"]) == (56, 71, 529, 337)  # the recognition area through the camera pose
        status, a = call(srv.url + "api/auto", {"config": st["config"]})
        status, an = call(srv.url + "api/analyze", {"config": a["config"]})
        assert sum(c["cubes"] for c in an["counts"]) == 6


@pytest.mark.parametrize(("args", "needle"), [
    (["--serve", "--auto"], "--serve cannot be combined with --auto"),
    (["--capture"], "--camera and --capture need --serve"),
    (["--serve"], "give one image source: IMAGE, --camera N or --capture (none given)"),
    (["{png}", "--serve", "--capture"], "(IMAGE and --capture given)"),
    (["--serve", "--camera", "{missing}"], "--camera: {missing} does not exist"),
    (["{png}", "--serve", "--out", "{missing}/v.yaml"], "--out: folder {missing} of {missing}/v.yaml does not exist"),
    (["{png}", "--serve", "--port", "{busy}"], "--port {busy}: cannot listen on 127.0.0.1:{busy}"),
])
def test_cli_serve_bad_input_is_one_line_and_exit_2(run_cli, scene, tmp_path: Path, args: list[str], needle: str) -> None:
    png, _, _ = scene
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen(1)
        fill = {"png": str(png), "missing": str(tmp_path / "nope"), "busy": str(busy.getsockname()[1])}
        argv = [a.format(**fill) for a in args]
        if "--out" not in argv:
            argv += ["--out", str(tmp_path / "v.yaml")]
        r = run_cli("tune-hsv", *argv)
    assert r.exit_code == 2, r.output
    assert needle.format(**fill) in r.err and len(r.err.strip().splitlines()) == 1, r.err
    assert "Traceback" not in r.output


def test_without_the_extra_serve_says_how_to_install_it(monkeypatch: pytest.MonkeyPatch, run_cli, scene,
                                                        tmp_path: Path) -> None:
    import builtins

    real_import = builtins.__import__

    def no_fastapi(name: str, *a, **k):
        if name == "fastapi":
            raise ImportError("No module named 'fastapi'")
        return real_import(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", no_fastapi)
    r = run_cli("tune-hsv", scene[0], "--serve", "--out", tmp_path / "v.yaml")
    assert r.exit_code == 2 and "needs fastapi (the tuner extra): pip install 'wsort[tuner]'" in r.err, r.output


def test_another_interface_only_with_a_warning(monkeypatch: pytest.MonkeyPatch, scene, tmp_path: Path) -> None:
    """--host 192.0.2.1 warns and lifts the loopback Host check (the socket itself stays on loopback here)."""
    import wsort.tuner.server as server

    real_bind = server._bind
    monkeypatch.setattr(server, "_bind", lambda host, port: real_bind("127.0.0.1", 0))
    monkeypatch.setattr(server.TunerServer, "run", lambda self: self.close())
    said: list[str] = []
    warned: list[str] = []
    server.serve_tuner(said.append, warned.append, out=tmp_path / "v.yaml", image=scene[0], host="192.0.2.1")
    assert len(warned) == 1 and "--host 192.0.2.1: the tuner is reachable from other machines" in warned[0]
    assert said[0].startswith("tuner at http://127.0.0.1:") and said[-1] == "tuner stopped"
    assert server.is_loopback("127.0.0.1") and server.is_loopback("::1") and server.is_loopback("localhost")
    assert not server.is_loopback("0.0.0.0") and not server.is_loopback("192.0.2.1")
    no_warning: list[str] = []
    server.serve_tuner(said.append, no_warning.append, out=tmp_path / "v.yaml", image=scene[0])
    assert no_warning == []


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_ctrl_c_stops_the_command_cleanly(scene, tmp_path: Path, sig: int) -> None:
    png, _, _ = scene
    wsort = Path(sys.executable).with_name("wsort")
    cmd = [str(wsort), "tune-hsv", str(png), "--serve", "--port", "0", "--out", str(tmp_path / "v.yaml")]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "COLUMNS": "200"})
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        m = re.search(r"tuner at (http://127\.0\.0\.1:\d+/)", line)
        assert m, line
        assert call(m.group(1) + "api/state")[0] == 200
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, (proc.returncode, err)
    assert "tuner stopped" in out and "Traceback" not in err, err


@pytest.mark.parametrize(("ci", "outcome"), [("true", r"\b2 errors\b"), ("", r"\b2 skipped\b")], ids=["ci", "local"])
def test_without_a_browser_the_browser_test_fails_in_ci_and_skips_locally(tmp_path: Path, ci: str,
                                                                           outcome: str) -> None:
    root = Path(__file__).resolve().parent.parent
    env = {**os.environ, "CI": ci, "PATH": str(tmp_path)}  # no chromium, no chromedriver on this PATH
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", "-rfs",
                        "tests/test_tuner_browser.py"], cwd=root, env=env, capture_output=True, text=True, timeout=120)
    assert re.search(outcome, r.stdout) and "passed" not in r.stdout, r.stdout + r.stderr  # both browser tests
    assert r.returncode == (1 if ci else 0)
    if ci:
        assert "the browser test cannot run in CI: no chromium / chromedriver on PATH" in r.stdout
