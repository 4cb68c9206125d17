"""Write the README's video frames: the capture, a grasp, a transfer and a release of ``wsort sort --scenario ABC``.

    .venv/bin/python docs/make_frames.py          # writes docs/frame-*.png

The run is deterministic: a first run finds the moments from its events, a second one records the video and
keeps the frames at those moments (as composed, before MP4 compression).
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from wsort.config import load_cell
from wsort.sim.episode import run_sort
from wsort.sim.video import VideoRecorder
from wsort.vision.drawing import write_png

HERE = Path(__file__).parent


def moments(events: list[dict]) -> dict[str, float]:
    """Simulated times [s] of the four frames, from a run's events."""
    t_capture = next(e["t"] for e in events if e["message"] == "image taken")
    t_held = next(e["t"] for e in events if e["state"] == "verify_grasp")
    t_released = next(e["t"] for e in events if e["state"] == "verify_place")
    return {"capture": t_capture + 0.3, "grasp": t_held - 0.12, "transfer": (t_held + t_released) / 2,
            "release": t_released - 0.08}


def main() -> None:
    cell = load_cell()
    when = moments(run_sort(cell, "ABC").to_yaml()["events"])
    kept: dict[str, np.ndarray] = {}
    write = VideoRecorder._write

    def keep(self: VideoRecorder, img: np.ndarray, times: int = 1) -> None:
        for name, t in when.items():
            if name not in kept and self.world.time >= t:
                kept[name] = img.copy()
        write(self, img, times)

    VideoRecorder._write = keep  # type: ignore[method-assign]
    with tempfile.TemporaryDirectory() as tmp:
        run_sort(cell, "ABC", video_path=Path(tmp) / "abc.mp4")
    for name, img in kept.items():
        print(write_png(HERE / f"frame-{name}.png", img), f"t = {when[name]:.2f} s")


if __name__ == "__main__":
    main()
