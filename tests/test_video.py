"""The demo video: the arm joined at its joints and framed whole, the wrist inset at captures, the result table,
and a file that appears atomically (unique temporary name, nothing replaced by an interrupted run)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from wsort.config import Cell


def _frames(path: Path) -> list[np.ndarray]:
    import cv2

    cap = cv2.VideoCapture(str(path))
    out = []
    while True:
        ok, img = cap.read()
        if not ok:
            break
        out.append(img)
    cap.release()
    return out


def test_connectors_join_every_link_of_the_arm_at_its_joints(cell: Cell) -> None:
    from wsort.sim.scene_view import connectors
    from wsort.sim.urdf_geometry import covers, load_robot_geometry

    geom = load_robot_geometry(cell.robot.urdf, cell.robot.package_dirs)
    extra: dict[str, list] = {}
    for c in connectors(geom):
        extra.setdefault(c.link, []).append(c.shape)
    # every movable joint's origin lies inside its parent link's drawn shapes (bar or hub), and the bar from the
    # link's own frame to it is covered all along: no gap between two links
    for j in geom.joints:
        shapes = geom.links.get(j.parent, [])
        if not shapes or j.kind == "fixed":
            continue
        end = j.T_child_to_parent[:3, 3]
        drawn = shapes + extra.get(j.parent, [])
        assert all(covers(drawn, end * s) for s in np.linspace(0, 1, 21)), j.name
    # without connectors the wx250s's boxes leave gaps (what the video used to show)
    upper = next(j for j in geom.joints if j.name == "elbow")
    assert not covers(geom.links["upper_arm_link"], upper.T_child_to_parent[:3, 3])


def test_the_view_frames_the_whole_arm_and_cell(cell: Cell) -> None:
    from wsort.sim import SimWorld
    from wsort.sim.scene_view import SceneView

    with SimWorld(cell) as world:
        view = SceneView(world, 640, 428)
        pts = view._framing_points([np.array(cell.robot.home), world.capture_configuration()])
        uv = view.project(pts)
        assert np.all(uv[:, 0] >= 0) and np.all(uv[:, 0] < 640) and np.all(uv[:, 1] >= 0) and np.all(uv[:, 1] < 428)
        img = view.render()
        view.close()
    assert img.shape == (428, 640, 3)
    dark = np.all(img < 60, axis=2)  # the arm is black: it is in the picture, well inside
    rows = np.where(dark.any(axis=1))[0]
    assert dark.sum() > 2000 and rows.min() > 5


def test_the_wrist_inset_shows_the_capture_with_detections_only_after_a_capture(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim import SimWorld
    from wsort.sim.video import INSET, INSET_HOLD_S, VideoRecorder
    from wsort.vision import Detection

    with SimWorld(cell) as world:
        world.set_arm(world.capture_configuration())
        rec = VideoRecorder(world, tmp_path / "v.mp4")
        x0, y0 = 640 - 8 - INSET[0], 8
        before = rec._compose()[y0:y0 + INSET[1], x0:x0 + INSET[0]].copy()
        rec.on_capture(world.capture(), world.time)
        rec.on_detections([Detection("red", 320.0, 240.0, 1024.0, 0.0, (0.2, 0.0))], world.time)
        shown = rec._compose()[y0:y0 + INSET[1], x0:x0 + INSET[0]]
        assert not np.array_equal(shown, before)
        assert np.array_equal(shown, rec._shot)  # the wrist image, detection box drawn on it
        world.step(int((INSET_HOLD_S + 0.1) * cell.sim_rate_hz))
        later = rec._compose()[y0:y0 + INSET[1], x0:x0 + INSET[0]]
        assert not np.array_equal(later, rec._shot)
        rec.abort()


def test_the_video_ends_on_the_result_table(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim import SimWorld
    from wsort.sim.executor import Robot
    from wsort.sim.video import FINAL_HOLD_S, FPS, VideoRecorder

    cube = SimpleNamespace(color="red", start=(0.2, 0.0, 0.01), final=(0.12, -0.245, 0.011), pad="red", sorted=True)
    result = SimpleNamespace(scenario="ABC", seed=0, lighting="neutral", success=True, cubes=[cube], task_time_s=9.4,
                             lower_bound_s=8.0, ratio=1.175, picks=1, retries=0, skipped=(), collisions=())
    with SimWorld(cell) as world:
        rec = VideoRecorder(world, tmp_path / "run.mp4")
        Robot(world, on_step=rec.on_step).hold(0.2)
        scene_frames = rec.frames
        rec.finish(result)
    frames = _frames(tmp_path / "run.mp4")
    assert len(frames) == scene_frames + FINAL_HOLD_S * FPS
    assert frames[-1].mean() < 0.6 * frames[scene_frames - 1].mean()  # darkened under the table


def test_two_recorders_with_the_same_path_do_not_collide(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim import SimWorld
    from wsort.sim.executor import Robot
    from wsort.sim.video import VideoRecorder

    path = tmp_path / "same.mp4"
    with SimWorld(cell) as a, SimWorld(cell) as b:
        ra, rb = VideoRecorder(a, path), VideoRecorder(b, path)
        assert ra._out.tmp != rb._out.tmp
        Robot(a, on_step=ra.on_step).hold(0.2)
        Robot(b, on_step=rb.on_step).hold(0.3)
        ra.close()
        rb.close()
    assert len(_frames(path)) == rb.frames
    assert list(tmp_path.iterdir()) == [path]


def test_an_interrupted_run_leaves_an_existing_video_untouched(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim.episode import run_sort

    path = tmp_path / "run.mp4"
    path.write_bytes(b"the previous video")

    def interrupt(ev: object) -> None:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sort(cell, "random", seed=1, cubes=1, video_path=path, on_event=interrupt)
    assert path.read_bytes() == b"the previous video"
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


def test_the_video_gets_the_mode_the_umask_gives(cell: Cell, tmp_path: Path) -> None:
    import os

    from wsort.sim import SimWorld
    from wsort.sim.video import VideoRecorder

    old = os.umask(0o022)
    try:
        with SimWorld(cell) as world:
            VideoRecorder(world, tmp_path / "m.mp4").close()
    finally:
        os.umask(old)
    assert (tmp_path / "m.mp4").stat().st_mode & 0o777 == 0o644


def test_a_symlinked_video_path_is_written_through(cell: Cell, tmp_path: Path) -> None:
    from wsort.sim import SimWorld
    from wsort.sim.video import VideoRecorder

    target = tmp_path / "real.mp4"
    target.write_bytes(b"old")
    link = tmp_path / "link.mp4"
    link.symlink_to(target)
    with SimWorld(cell) as world:
        VideoRecorder(world, link).close()
    assert link.is_symlink() and target.stat().st_size > 1000
    with pytest.raises(Exception, match="--video"), SimWorld(cell) as world:
        VideoRecorder(world, tmp_path)  # a folder


def test_a_mesh_robot_is_drawn_from_its_meshes_without_connectors() -> None:
    pybullet_data = pytest.importorskip("pybullet_data")
    from wsort.sim.scene_view import connectors
    from wsort.sim.urdf_geometry import load_robot_geometry

    root = Path(pybullet_data.getDataPath())
    geom = load_robot_geometry(root / "franka_panda" / "panda.urdf", [root])
    meshes = [s for shapes in geom.links.values() for s in shapes if s.kind == "mesh"]
    assert len(meshes) >= 8 and all(s.mesh is not None and s.mesh.is_file() for s in meshes)
    assert connectors(geom) == []  # meshes already reach the joints
