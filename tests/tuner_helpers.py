"""Shared by the tuner's tests: a simulated capture on disk, a server on a free loopback port, JSON calls."""

from __future__ import annotations

import json
import urllib.error
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from wsort.camera import Frame

SCENE = ("random", 0, "neutral", 6)  # scenario, seed, lighting, cubes: two cubes of each of red, green, blue
CENTRE_TOLERANCE_PX = 2.0  # a detection's centre vs the ground truth's top-face centre [px]


def write_capture(folder: Path, cell: Any) -> tuple[Path, Frame]:
    """The SCENE's capture as ``folder/capture.png`` with its sidecar."""
    from wsort.sim.capture import capture_sim

    scenario, seed, lighting, cubes = SCENE
    frame = capture_sim(cell, scenario, seed, lighting, cubes)
    png, _ = frame.save(folder / "capture.png")
    return png, frame


def truth_pixels(frame: Frame, cell: Any) -> list[tuple[str, float, float]]:
    """Ground truth: (colour, u, v) of every cube's top-face centre [px]."""
    assert frame.T_camera_to_base is not None
    out = []
    for c in frame.truth:
        top = np.array(c.position) + [0.0, 0.0, cell.cube.edge / 2]
        u, v = frame.camera.project(top[None, :], frame.T_camera_to_base, distort=True)[0]
        out.append((c.color, float(u), float(v)))
    return out


def matches_truth(detections: list[Any], truth: list[tuple[str, float, float]]) -> bool:
    """Every cube detected once, in its colour, within CENTRE_TOLERANCE_PX; nothing else."""
    if len(detections) != len(truth):
        return False
    left = list(truth)
    for d in detections:
        near = [t for t in left if t[0] == d.color and np.hypot(t[1] - d.u, t[2] - d.v) <= CENTRE_TOLERANCE_PX]
        if not near:
            return False
        left.remove(near[0])
    return not left


@contextmanager
def running_tuner(**options: Any) -> Iterator[Any]:
    """A tuner serving in a thread on a free loopback port (``open_tuner`` options)."""
    from wsort.tuner import open_tuner

    server = open_tuner(port=0, **options).start()
    try:
        yield server
    finally:
        server.stop()


def call(url: str, body: Any = None, headers: dict[str, str] | None = None) -> tuple[int, Any]:
    """GET (or POST ``body`` as JSON) and return (status, decoded JSON)."""
    data = None if body is None else json.dumps(body).encode()
    h = {"Content-Type": "application/json"} if body is not None else {}
    h.update(headers or {})
    req = urllib.request.Request(url, data=data, headers=h, method="POST" if body is not None else "GET")
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"{}")
