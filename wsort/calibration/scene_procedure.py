"""The scene camera's calibration procedure in the simulated cell: the arm carries the marker to known points.

See :mod:`wsort.calibration.scene` for the model and the file. The arm moves by planned, collision-checked
motions (no teleport); the known point is the marker's centre from forward kinematics of the *measured* joint
positions; the pixel is the marker's centroid in the scene camera's image. Nothing here reads the simulator's
ground truth: the world only renders the marker where the tool is.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from wsort.calibration.scene import (
    FIT_HEIGHTS,
    GRID_X,
    GRID_Y,
    HELDOUT_HEIGHT,
    SceneCalibration,
    find_marker,
    fit_camera_pose,
    now_iso,
)
from wsort.config import Cell
from wsort.errors import PlanningError, UnreachableError

if TYPE_CHECKING:  # the simulated cell drives the procedure; nothing here imports it at run time but the runner
    from wsort.sim.cell import SimCell
    from wsort.sim.world import SimWorld
    from wsort.vision import VisionConfig

log = logging.getLogger(__name__)

SETTLE_S = 0.1  # [s] the arm holds still before each image


@dataclass(frozen=True)
class SceneCalibrationRun:
    """A calibration and what it saw: the points the arm could not reach or the camera could not see."""

    calibration: SceneCalibration
    skipped: tuple[str, ...]


def heldout_grid() -> list[tuple[float, float, float]]:
    """Held-out marker centres [m]: the midpoints between the fitting grid's, at the objects' top-face height."""
    xs = [(a + b) / 2 for a, b in itertools.pairwise(GRID_X)]
    ys = [(a + b) / 2 for a, b in itertools.pairwise(GRID_Y)]
    return [(x, y, HELDOUT_HEIGHT) for x in xs for y in ys]


def fit_grid() -> list[tuple[float, float, float]]:
    """Fitting marker centres [m]: the grid at every fitting height."""
    return [(x, y, z) for z in FIT_HEIGHTS for x in GRID_X for y in GRID_Y]


def run_scene_calibration(cell: Cell, *, lighting: str = "neutral", seed: int = 0, noise: float = 0.0,
                          progress: Callable[[str], None] | None = None,
                          fit: list[tuple[float, float, float]] | None = None,
                          heldout: list[tuple[float, float, float]] | None = None, vision_path: str | Path | None = None,
                          color: str = "red") -> SceneCalibrationRun:
    """Calibrate the cell's scene camera to its robot in simulation (see the module docstring).

    Args:
        fit, heldout: Marker centres [m] to visit (default :func:`fit_grid`, :func:`heldout_grid`).

    Raises:
        ConfigError: The cell has no scene camera.
        DetectionError: Too few points were reached and seen to fit.
    """
    from wsort.motion.planner import MotionPlanner
    from wsort.resources import calib_path
    from wsort.sim import SimWorld
    from wsort.sim.cell import SimCell
    from wsort.sim.marker import MARKER_AHEAD, MARKER_BELOW, ToolMarker
    from wsort.vision import load_vision

    vision = load_vision(vision_path if vision_path is not None else calib_path("vision.yaml"))
    fit = fit_grid() if fit is None else fit
    heldout = heldout_grid() if heldout is None else heldout
    skipped: list[str] = []
    with SimWorld(cell, lighting, None, seed=seed, noise=noise) as world:
        camera = world.scene_camera
        planner = MotionPlanner(cell)
        kin = planner.kin
        world.set_arm(planner.capture_configuration())  # set-up: the session starts at the capture pose
        # the marker's centre in the tool frame [m]; the tool turned so that it is held towards the camera
        offset = kin.approach * MARKER_BELOW + kin.reference * MARKER_AHEAD
        T_cam = cell.scene_camera.T_camera_to_cell() if cell.scene_camera is not None else np.eye(4)
        marker = ToolMarker(world, offset)
        with SimCell(world, seed=seed) as sim:

            def visit(pt: tuple[float, float, float], label: str) -> tuple[np.ndarray, np.ndarray] | None:
                x, y, z = pt
                q = sim.arm_q()
                # the reference axis along the horizontal direction to the camera (its design pose: roughly)
                yaw = float(np.arctan2(-(T_cam[0, 3] - x), T_cam[1, 3] - y))
                ahead = np.array([-np.sin(yaw), np.cos(yaw)]) * MARKER_AHEAD
                try:
                    q_goal = kin.ik(kin.top_down(x - ahead[0], y - ahead[1], z + MARKER_BELOW, yaw), q, target=label)
                    move = planner.plan_to(q, q_goal, planner.obstacles(), name=label)
                except (UnreachableError, PlanningError) as exc:
                    skipped.append(f"{label} ({x:.3f}, {y:.3f}, {z:.3f}) m: {exc}")
                    return None
                sim.execute(move.trajectory)
                sim.wait(SETTLE_S)
                T = kin.T_tool_to_base(sim.arm_q())  # where the arm says the tool is
                at = T[:3, :3] @ offset + T[:3, 3]
                marker.sync()
                uv = find_marker(world.capture_scene().image)
                if uv is None:
                    skipped.append(f"{label} ({x:.3f}, {y:.3f}, {z:.3f}) m: the marker is not seen (hidden?)")
                    return None
                if progress is not None:
                    progress(f"{label}: marker at ({at[0]:.3f}, {at[1]:.3f}, {at[2]:.3f}) m -> pixel "
                             f"({uv[0]:.2f}, {uv[1]:.2f})")
                return at, np.array(uv)

            seen = [v for i, pt in enumerate(fit) if (v := visit(pt, f"point {i + 1}/{len(fit)}")) is not None]
            held = [v for i, pt in enumerate(heldout) if (v := visit(pt, f"test point {i + 1}/{len(heldout)}")) is not None]
            marker.remove()
            pts, uv = np.array([a for a, _ in seen]).reshape(-1, 3), np.array([b for _, b in seen]).reshape(-1, 2)
            T = fit_camera_pose(pts, uv, camera.K, camera.dist)
            cal = SceneCalibration(camera.K, camera.dist, (camera.width, camera.height), T, pts, uv, np.zeros((0, 3)),
                                   np.zeros(0), cell.robot.name, now_iso())
            # objects, as the learner sees them: a cube put at each held-out point (a person does it on a real
            # rig), the arm parked out of the way; the shared detection, the fitted pose, the top-face plane
            q = sim.arm_q()
            sim.execute(planner.plan_to(q, np.array(cell.robot.home), planner.obstacles(), name="park").trajectory)
            cube_xy, cube_err = _cube_errors(cell, sim, world, cal, [(x, y) for x, y, _ in heldout], vision, color,
                                             skipped)
    h_pts = np.array([a for a, _ in held]).reshape(-1, 3)
    errors = np.array([1000 * float(np.linalg.norm(cal.pixel_to_plane(b, float(a[2]))[0] - a[:2])) for a, b in held])
    import dataclasses

    cal = dataclasses.replace(cal, heldout_points=h_pts, heldout_error_mm=errors, cube_points=cube_xy,
                              cube_error_mm=cube_err)
    return SceneCalibrationRun(cal, tuple(skipped))


def _cube_errors(cell: Cell, sim: SimCell, world: SimWorld, cal: SceneCalibration, points: list[tuple[float, float]],
                 vision: VisionConfig, color: str, skipped: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Held-out table-position errors [mm] of cubes put at ``points`` [m] and found by the shared detection."""
    from wsort.teach.vision import TableView, detect_scene, scene_vision

    view = TableView.of(cal, cell, cell.cube.edge)
    cfg = scene_vision(vision, view, cell)
    got, errs = [], []
    for x, y in points:
        sim.request_placement(color, (x, y), f"put a {color} cube at ({x:.3f}, {y:.3f}) m")
        sim.wait(SETTLE_S)
        dets = [d for d in detect_scene(world.capture_scene().image, view, cfg)
                if d.color == color and d.table_xy is not None]
        sim.request_removal(f"take the {color} cube away")
        if len(dets) != 1:
            skipped.append(f"cube at ({x:.3f}, {y:.3f}) m: {len(dets)} {color} cubes seen")
            continue
        got.append((x, y))
        at = dets[0].table_xy
        assert at is not None  # kept only with a table position
        errs.append(1000 * float(np.hypot(at[0] - x, at[1] - y)))
    return np.array(got).reshape(-1, 2), np.array(errs)


__all__ = ["SceneCalibrationRun", "fit_grid", "heldout_grid", "run_scene_calibration"]
