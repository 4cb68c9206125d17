"""The calibration procedure: the arm visits points, a cube is placed under the tool, the camera sees it."""

from __future__ import annotations

import datetime as _dt
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wsort.calibration.file import Calibration
from wsort.calibration.models import DEFAULT_METHOD, METHODS, PixelToTable, fit_model
from wsort.cell.interface import CellInterface
from wsort.config import Cell
from wsort.errors import DetectionError, InputError
from wsort.motion.collision import cube_obstacle
from wsort.vision.thresholds import VisionConfig

log = logging.getLogger(__name__)

POINT_INSET = 0.02  # [m] calibration and test points keep this far inside the recognition area's edge
VISIT_HEIGHT = 0.05  # [m] tool height above the table when visiting a calibration point
ATTEMPTS_PER_POINT = 3
HELDOUT_POINTS = 8

# The published sorting work's errors on 8 test points (mean, max) [mm], for comparison.
PUBLISHED_MM = {
    "affine, undistorted camera": (11.7, 19.9),
    "affine, without undistortion": (38.1, 74.0),
    "ARTag markers": (8.4, 18.4),
}


def spread_points(cell: Cell, n: int, inset: float = POINT_INSET) -> np.ndarray:
    """``n`` table points (x, y) [m] spread over the recognition area by farthest-point sampling of a grid.

    The first four are the inset corners, then the centre, then edge midpoints: 5 points give the
    corners and the centre, 9 a 3x3 grid.
    """
    if n < 1:
        raise InputError(f"--points: expected at least 1, got {n}")
    a = cell.recognition_area
    xs = np.linspace(a.x[0] + inset, a.x[1] - inset, 9)
    ys = np.linspace(a.y[0] + inset, a.y[1] - inset, 13)
    grid = np.array([(x, y) for x in xs for y in ys])
    corners = [grid[0], grid[12], grid[-13], grid[-1]]
    chosen = [c for c in corners[: min(n, 4)]]
    d = np.min([np.linalg.norm(grid - c, axis=1) for c in chosen], axis=0)
    while len(chosen) < n:
        # farthest from the chosen ones; ties broken by closeness to the centre, then grid order
        centre = np.array(a.center)
        score = d - 1e-6 * np.linalg.norm(grid - centre, axis=1)
        k = int(np.argmax(score))
        if d[k] <= 1e-9:
            raise InputError(f"--points: {n} points do not fit in the recognition area")
        chosen.append(grid[k])
        d = np.minimum(d, np.linalg.norm(grid - grid[k], axis=1))
    return np.array(chosen[:n])


def heldout_points(cell: Cell, fit: np.ndarray, count: int = HELDOUT_POINTS) -> np.ndarray:
    """Test points (a 2 x count/2 grid at the quarter positions), none within 1 cm of a fitting point."""
    a = cell.recognition_area
    cols = max(1, math.ceil(count / 2))
    xs = np.linspace(a.x[0], a.x[1], 5)[[1, 3]]
    ys = a.y[0] + (np.arange(cols) + 0.5) * (a.y[1] - a.y[0]) / cols
    pts = np.array([(x, y) for x in xs for y in ys])[:count]
    if len(fit):
        keep = np.min(np.linalg.norm(pts[:, None, :] - fit[None, :, :], axis=2), axis=1) > 0.01
        pts = pts[keep]
    return pts


@dataclass(frozen=True)
class Observation:
    xy: np.ndarray  # table position [m]
    uv: np.ndarray  # detected pixel (as seen, distorted) [px]
    attempts: int


@dataclass(frozen=True)
class CalibrationRun:
    """What a calibration run measured: the fitting and held-out observations and every model's errors."""

    calibration: Calibration
    fit: list[Observation]
    heldout: list[Observation]
    errors_mm: dict[str, np.ndarray]  # method -> held-out errors
    undistorted: bool


def run_calibration(cell: Cell, *, points: int = 5, method: str = DEFAULT_METHOD, lighting: str = "neutral",
                    seed: int = 0, distortion: tuple[float, float] = (0.0, 0.0), noise: float = 0.0,
                    vision_path: str | Path | None = None, color: str = "red", undistort: bool = True,
                    holdout: int = HELDOUT_POINTS, prompt: Callable[[str], None] | None = None,
                    progress: Callable[[str], None] | None = None, rerun_path: str | Path | None = None) -> CalibrationRun:
    """Run the automatic calibration in the simulated cell (:func:`calibrate_cell` on a
    :class:`~wsort.sim.cell.SimCell`) and fit every model.

    Args:
        points: Number of calibration points.
        method: The model saved (all are fitted and compared).
        undistort: Undistort detections with the camera's known intrinsics before fitting.
        prompt: Called before each capture with an instruction for a person (``--interactive``).
        progress: Called with a short status line per step.
        rerun_path: Record the session to this Rerun ``.rrd`` file (:mod:`wsort.sim.recording`).

    Raises:
        DetectionError: The cube was not seen at a point after :data:`ATTEMPTS_PER_POINT` tries.
    """
    from wsort.resources import calib_path
    from wsort.sim import SimWorld
    from wsort.sim.cell import SimCell
    from wsort.vision import load_vision

    if method not in METHODS:
        raise InputError(f"--method: {method!r} is not one of: {', '.join(METHODS)}")
    if color not in cell.colors:
        raise InputError(f"--color: {color!r} is not one of: {', '.join(cell.colors)}")
    vpath = Path(vision_path) if vision_path is not None else calib_path("vision.yaml")
    vcfg = load_vision(vpath)
    with SimWorld(cell, lighting, None, seed=seed, distortion=distortion, noise=noise) as world:
        world.set_arm(world.capture_configuration())  # the session starts at the capture pose (set-up)
        if rerun_path is None:
            with SimCell(world, seed=seed) as sim:
                return calibrate_cell(cell, sim, vcfg, points=points, method=method, color=color, undistort=undistort,
                                      holdout=holdout, prompt=prompt, progress=progress, vision_source=str(vpath))
        from wsort.cell.observed import ObservedCell
        from wsort.sim.recording import RerunRecorder

        rec = RerunRecorder(world, rerun_path, f"calibrate {points} points", {
            "points": points, "method": method, "lighting": lighting, "distortion": distortion, "noise": noise,
            "robot": cell.robot.name}, vision=vcfg)

        def report(message: str) -> None:
            rec.log_message("calibrate", message, world.time)
            if progress is not None:
                progress(message)

        try:
            with SimCell(world, on_step=rec.on_step, seed=seed) as sim:
                run = calibrate_cell(cell, ObservedCell(sim, [rec]), vcfg, points=points, method=method, color=color,
                                     undistort=undistort, holdout=holdout, prompt=prompt, progress=report,
                                     vision_source=str(vpath))
            for m, e in run.errors_mm.items():
                rec.log_message("result", f"{m}: held-out error mean {e.mean():.3f} mm, max {e.max():.3f} mm", world.time)
        except Exception as exc:
            rec.fail(exc)
            raise
        except BaseException:
            rec.abort()
            raise
        rec.finish()
        return run


def calibrate_cell(cell: Cell, iface: CellInterface, vision: VisionConfig, *, points: int = 5,
                   method: str = DEFAULT_METHOD, color: str = "red", undistort: bool = True,
                   holdout: int = HELDOUT_POINTS, prompt: Callable[[str], None] | None = None,
                   progress: Callable[[str], None] | None = None,
                   vision_source: str = "the vision file") -> CalibrationRun:
    """The course's calibration procedure on any cell, through its interface alone.

    The arm moves (planned, collision-checked motions) to a point above each calibration point; the cell is
    asked to put a cube right under the tool (the simulation places it; on a real rig a person does); the
    arm moves back to the capture pose, around the cube; the camera sees it; the pair (pixel, tool position
    from the arm's own joint readings) is recorded. Then the cube is put at the held-out points, with the
    arm at the capture pose, and every model's error is measured there.

    Args:
        vision_source: The vision file ``vision`` was read from, named when the cube is not seen.

    Raises:
        DetectionError: The cube was not seen at a point after :data:`ATTEMPTS_PER_POINT` tries.
        UnreachableError, PlanningError: A point cannot be visited.
    """
    from wsort.motion.planner import MotionPlanner
    from wsort.vision import detect

    if method not in METHODS:
        raise InputError(f"--method: {method!r} is not one of: {', '.join(METHODS)}")
    fit_xy = spread_points(cell, points)
    test_xy = heldout_points(cell, fit_xy, holdout)
    planner = MotionPlanner(cell)
    kin = planner.kin
    q_capture = planner.capture_configuration(iface.arm_q())
    camera = None

    def go(q_goal: np.ndarray, name: str, cube: tuple[float, float] | None = None) -> None:
        q = iface.arm_q()
        if np.max(np.abs(q - q_goal)) <= 1e-3:
            return
        extra = [cube_obstacle("calibration cube", cube[0], cube[1], 0.0, cell.cube.edge)] if cube else []
        iface.execute(planner.plan_to(q, q_goal, planner.obstacles((), extra=extra), name=name).trajectory)

    def observe(xy: np.ndarray, label: str, under_tool: bool) -> Observation:
        nonlocal camera
        if under_tool:  # the arm visits the point; the cube goes right under the tool
            q_pt = kin.ik(kin.top_down(float(xy[0]), float(xy[1]), VISIT_HEIGHT, 0.0), q_capture, target=label)
            go(q_pt, f"to {label}")
            at = kin.T_tool_to_base(iface.arm_q())[:2, 3]  # where the robot says its tool is
            what = f"{label}: place the {color} cube under the tool at ({at[0]:.3f}, {at[1]:.3f}) m"
        else:
            at = np.asarray(xy, dtype=float)
            what = f"{label}: place the {color} cube at ({at[0]:.3f}, {at[1]:.3f}) m"
        if prompt is not None:
            prompt(what + ", press Enter")
        iface.request_placement(color, (float(at[0]), float(at[1])), what)
        try:
            go(q_capture, "to capture", cube=(float(at[0]), float(at[1])))
            for attempt in range(1, ATTEMPTS_PER_POINT + 1):
                frame = iface.capture()
                camera = frame.camera
                found = [d for d in detect(frame.image, vision) if d.color == color]
                if len(found) == 1:
                    if progress:
                        progress(f"{label}: ({at[0]:.3f}, {at[1]:.3f}) m -> pixel ({found[0].u:.2f}, {found[0].v:.2f})")
                    return Observation(at, np.array([found[0].u, found[0].v]), attempt)
                log.info("%s: attempt %d saw %d %s cubes; retrying", label, attempt, len(found), color)
                iface.wait(0.1)
        finally:
            iface.request_removal(f"{label}: take the {color} cube away")
        raise DetectionError(f"calibration {label}: the {color} cube at ({at[0]:.3f}, {at[1]:.3f}) m was not "
                             f"detected in {ATTEMPTS_PER_POINT} captures (check {vision_source} and the lighting)")

    fit_obs = [observe(xy, f"point {i + 1}/{len(fit_xy)}", True) for i, xy in enumerate(fit_xy)]
    held_obs = [observe(xy, f"test point {i + 1}/{len(test_xy)}", False) for i, xy in enumerate(test_xy)]
    tool_pos = kin.T_tool_to_base(q_capture)[:3, 3]
    assert camera is not None
    K = camera.K if undistort else None
    dist = camera.dist if undistort else (0.0, 0.0)
    uv = np.array([o.uv for o in fit_obs])
    xy = np.array([o.xy for o in fit_obs])
    h_uv = np.array([o.uv for o in held_obs]).reshape(-1, 2)
    h_xy = np.array([o.xy for o in held_obs]).reshape(-1, 2)
    errors: dict[str, np.ndarray] = {}
    models: dict[str, PixelToTable] = {}
    for m in METHODS:
        try:
            shell = PixelToTable(m, np.zeros(0), K, dist)
            models[m] = PixelToTable(m, fit_model(m, shell.undistort(uv), xy), K, dist)
            errors[m] = 1000 * np.linalg.norm(models[m].pixel_to_table(h_uv) - h_xy, axis=1)
        except InputError:
            if m == method:
                raise
    comparison = {m: {"mean": round(float(e.mean()), 4), "max": round(float(e.max()), 4)} for m, e in errors.items()}
    cal = Calibration(models[method], tuple(float(v) for v in q_capture), (float(tool_pos[0]), float(tool_pos[1]),
                      float(tool_pos[2])), uv, xy, h_xy, errors[method],
                      _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), comparison, cell.robot.name)
    return CalibrationRun(cal, fit_obs, held_obs, errors, undistort)


