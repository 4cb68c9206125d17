"""A Rerun recording (``.rrd``) of one run: everything that happened, on the simulated timeline ``sim_time``.

Open it with ``wsort view FILE.rrd`` (or ``rerun FILE.rrd``). Needs the optional extra ``pip install wsort[viz]``
(rerun-sdk); it is imported only when a recording is made. The entities:

=====================================  ==============================================================================
``world``                              the cell frame (x forward, y left, z up, metres)
``world/table``, ``world/pads/<c>``    the table and the pads (static boxes)
``world/robot/<link>``                 each URDF link's pose T_link_to_cell at 30 Hz (physics), with its shapes as
                                       children ``shape_<i>`` (boxes, cylinders, spheres from the URDF's visual
                                       geometry, or its collision geometry where a link has no visual; meshes as
                                       Asset3D)
``world/ground_truth/cube_<i>``        GROUND TRUTH, for scoring only: each cube's true pose at 30 Hz
``world/belief/cubes``                 what the loop believed: each capture's detections mapped to the table
``world/wrist_camera``                 the wrist camera's pose and pinhole at each capture; ``.../image`` the image
                                       (JPEG), ``.../image/detections`` the detections as 2D boxes and labels
``world/paths/<k>/planned``            the tool's path as planned (forward kinematics of the trajectory), at its start
``world/paths/<k>/executed``           the tool's path as executed (forward kinematics of the measured joints)
``joints/<quantity>/<joint>``          position [rad], velocity [rad/s], acceleration [rad/s^2] per physics step
                                       (measured; finite differences), ``.../lower`` and ``.../upper`` their limits
``loop/events``, ``loop/state``        every state-machine event, and each change of state, as text logs
``loop/picks``                         one entry per pick attempt (the count in results.yaml)
``cubes/<colour>_<n>/milestones``      per cube the loop saw: seen, picked, verified (held), placed
``run/result``                         the scored result at the end (a text document)
=====================================  ==============================================================================

Recording costs little time on the run's critical path: poses are read at 30 Hz into buffers and sent as
columns when the run ends; images are compressed once per capture.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wsort.camera import Frame
from wsort.cell.results import ExecutionResult, StepEvent, ToolReading
from wsort.errors import InputError
from wsort.motion.trajectory import Trajectory
from wsort.sim._pybullet import p
from wsort.sim.observer import RunObserver
from wsort.sim.rrd import RrdFile
from wsort.sim.world import SimWorld

log = logging.getLogger(__name__)

TIMELINE = "sim_time"
POSE_RATE_HZ = 30.0  # [Hz] link and cube poses, tool paths (the video's frame rate)
JPEG_QUALITY = 90
SAME_CUBE_M = 0.03  # [m] a detection this close to a cube seen before (same colour) is that cube
INSTALL_HINT = "pip install 'wsort[viz]' (or pip install rerun-sdk)"
LIMIT_RGB = (220, 60, 60)
QUANTITIES = ("position", "velocity", "acceleration")


def import_rerun(option: str = "--rerun") -> Any:
    """The ``rerun`` module, or an :class:`~wsort.errors.InputError` saying how to install it."""
    try:
        import rerun
    except ImportError:
        raise InputError(f"{option}: the Rerun SDK is not installed: {INSTALL_HINT}") from None
    return rerun


def _rgb(rgba: Sequence[float]) -> tuple[int, int, int]:
    return int(255 * rgba[0]), int(255 * rgba[1]), int(255 * rgba[2])


def _quat_xyzw(R: np.ndarray) -> list[float]:
    """Unit quaternion (x, y, z, w) of a rotation matrix."""
    from wsort.sim.scene_view import position_quaternion

    T = np.eye(4)
    T[:3, :3] = R
    return position_quaternion(T)[1]


def _blueprint() -> Any:
    """The viewer's default layout: the cell in 3D; the wrist camera and the event logs; the joint series."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="cell (ground truth: world/ground_truth)"),
        rrb.Vertical(rrb.Spatial2DView(origin="world/wrist_camera/image", name="wrist camera"),
                     rrb.TextLogView(origin="loop", name="state machine"),
                     rrb.TextLogView(origin="cubes", name="per cube")),
        rrb.Vertical(*(rrb.TimeSeriesView(origin=f"joints/{q}", name=f"{q} [{u}]")
                       for q, u in zip(QUANTITIES, ("rad", "rad/s", "rad/s^2"), strict=True))),
        column_shares=[3, 2, 2]), collapse_panels=True)


@dataclass
class _Track:
    """A cube as the loop saw it (from detections only)."""

    name: str
    color: str
    xy: tuple[float, float]


@dataclass
class _Move:
    trajectory: Trajectory
    t0: float
    i0: int  # index of the first step buffered during the move
    i1: int | None = None
    t1: float | None = None


@dataclass
class _CubeTruth:
    name: str
    color: str
    cube: Any  # the SimCube (held: its id() stays unique)
    t: list[float] = field(default_factory=list)
    pos: list[tuple[float, float, float]] = field(default_factory=list)
    quat: list[tuple[float, float, float, float]] = field(default_factory=list)
    gone_t: float | None = None


class RerunRecorder(RrdFile, RunObserver):
    """Records a run to ``path`` (written atomically when the run ends).

    Args:
        world: The world of the run (read for the arm's and the cubes' poses: the recording's ground truth).
        path: The ``.rrd`` file.
        title: What ran, e.g. ``"sort ABC seed 0"`` (the recording's name).
        info: Shown as the run's description (``run/info``), e.g. scenario, seed, lighting.
        vision: For a run whose loop does not report detections (calibration): detect in each image with it.

    Raises:
        InputError: Rerun is not installed, or the path is not a writable ``.rrd`` path.
    """

    kind = "rerun"

    def __init__(self, world: SimWorld, path: str | Path, title: str = "wsort run", info: dict[str, Any] | None = None,
                 vision: Any = None) -> None:
        rr = import_rerun()
        self.rr = rr
        self.world = world
        self.vision = vision
        self._open_rrd(rr, path, title, _blueprint())
        self._t_last = 0.0  # [s] the latest time anything was logged at
        self._every = max(1, round(world.cell.sim_rate_hz / POSE_RATE_HZ))
        self._T_base = world.cell.robot.T_base_to_cell()
        self._steps_t: list[float] = []
        self._steps_q: list[np.ndarray] = []
        self._links = sorted((i, n) for n, i in world.link_index.items() if i >= 0)
        self._pose_t: list[float] = []
        self._link_pos: list[np.ndarray] = []
        self._link_quat: list[np.ndarray] = []
        self._cubes: dict[int, _CubeTruth] = {}  # by id() of the SimCube, while on the table
        self._cubes_gone: list[_CubeTruth] = []
        self._moves: list[_Move] = []
        self._tracks: list[_Track] = []
        self._target: _Track | None = None
        self._picks_seen = 0
        self._pick_verified = False
        self._state = ""
        self.counts = {"captures": 0, "events": 0, "picks": 0, "moves": 0}
        self._static(info or {})
        self._sample()

    # ------------------------------------------------------------------ helpers
    def _at(self, t: float) -> None:
        self._t_last = max(self._t_last, float(t))
        self.rec.set_time(TIMELINE, duration=float(t))

    def _static(self, info: dict[str, Any]) -> None:
        rr, rec, cell = self.rr, self.rec, self.world.cell
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        t = cell.table
        rec.log("world/table", rr.Boxes3D(centers=[[*t.center, -cell.table_thickness / 2]],
                                          half_sizes=[[t.size[0] / 2, t.size[1] / 2, cell.table_thickness / 2]],
                                          colors=[_rgb(cell.table_rgba)], fill_mode="solid"), static=True)
        for name, pad in cell.pads.items():
            rgba = [v * cell.pad_color_scale for v in cell.colors[name][:3]]
            rec.log(f"world/pads/{name}", rr.Boxes3D(
                centers=[[*pad.area.center, cell.pad_thickness / 2 + 1e-4]],
                half_sizes=[[pad.area.size[0] / 2, pad.area.size[1] / 2, cell.pad_thickness / 2]],
                colors=[_rgb(rgba)], fill_mode="solid", labels=[f"{name} pad"]), static=True)
        a = cell.recognition_area
        rec.log("world/recognition_area", rr.LineStrips3D(
            [[(a.x[0], a.y[0], 0.002), (a.x[1], a.y[0], 0.002), (a.x[1], a.y[1], 0.002), (a.x[0], a.y[1], 0.002),
              (a.x[0], a.y[0], 0.002)]], colors=[(250, 220, 60)], radii=0.001), static=True)
        self._robot_shapes()
        for q in self._limits():
            for name in cell.robot.arm_joints:
                for which in ("lower", "upper"):
                    rec.log(f"joints/{q}/{name}/{which}", rr.SeriesLines(colors=[LIMIT_RGB], widths=1.0,
                                                                         names=[f"{name} {which} limit"]), static=True)
        text = "\n".join(f"- **{k}**: {v}" for k, v in info.items())
        rec.log("run/info", rr.TextDocument(text or "wsort run", media_type="text/markdown"), static=True)

    def _robot_shapes(self) -> None:
        from wsort.sim.scene_view import connectors
        from wsort.sim.urdf_geometry import load_robot_geometry

        rr, rec, robot = self.rr, self.rec, self.world.cell.robot
        geom = load_robot_geometry(robot.urdf, robot.package_dirs)
        base = next(n for n, i in self.world.link_index.items() if i < 0)
        T = self._T_base
        rec.log(f"world/robot/{base}", rr.Transform3D(translation=T[:3, 3], quaternion=_quat_xyzw(T[:3, :3])),
                static=True)
        drawn: list[tuple[str, Any]] = [(f"world/robot/{link}/shape_{i}", s) for link, shapes in geom.links.items()
                                        for i, s in enumerate(shapes)]
        per_link: dict[str, int] = {}
        for con in connectors(geom):  # bars and hubs joining the shapes at the joints, as in the video
            k = per_link[con.link] = per_link.get(con.link, -1) + 1
            drawn.append((f"world/robot/{con.link}/joint_{k}", con.shape))
        for ent, s in drawn:
            Ts = s.T_shape_to_link
            rec.log(ent, rr.Transform3D(translation=Ts[:3, 3], quaternion=_quat_xyzw(Ts[:3, :3])), static=True)
            color = [_rgb(s.rgba)]
            if s.kind == "box":
                rec.log(ent, rr.Boxes3D(half_sizes=[[v / 2 for v in s.size]], colors=color, fill_mode="solid"),
                        static=True)
            elif s.kind == "cylinder":
                rec.log(ent, rr.Cylinders3D(radii=[s.size[0]], lengths=[s.size[1]], colors=color, fill_mode="solid"),
                        static=True)
            elif s.kind == "sphere":
                rec.log(ent, rr.Ellipsoids3D(radii=[s.size[0]], colors=color, fill_mode="solid"), static=True)
            elif s.kind == "mesh" and s.mesh is not None:
                if s.mesh.suffix.lower() not in (".obj", ".stl", ".glb", ".gltf"):
                    log.warning("%s: mesh format %s not drawn in the recording", s.mesh, s.mesh.suffix)
                    continue
                rec.log(ent, rr.Transform3D(translation=Ts[:3, 3], quaternion=_quat_xyzw(Ts[:3, :3]),
                                            scale=list(s.size)), static=True)
                rec.log(ent, rr.Asset3D(path=s.mesh, albedo_factor=_rgb(s.rgba)), static=True)

    def _limits(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        cell, kin = self.world.cell, self.world.kin
        v, a = np.asarray(cell.limits.velocity), np.asarray(cell.limits.acceleration)
        return {"position": (np.asarray(kin.lower), np.asarray(kin.upper)), "velocity": (-v, v), "acceleration": (-a, a)}

    def _sample(self) -> None:
        """Buffer every link's and cube's pose now (physics ground truth)."""
        w = self.world
        t = w.time
        if self._pose_t and t <= self._pose_t[-1] + 1e-12:
            return
        states = p.getLinkStates(w.robot, [i for i, _ in self._links], computeForwardKinematics=True,
                                 physicsClientId=w.client)
        self._pose_t.append(t)
        self._link_pos.append(np.array([s[4] for s in states]))
        self._link_quat.append(np.array([s[5] for s in states]))
        present = set()
        for cube in w.cubes:  # by object, not body id: PyBullet reuses the id of a removed body
            present.add(id(cube))
            truth = self._cubes.get(id(cube))
            if truth is None:
                n = len(self._cubes) + len(self._cubes_gone)
                truth = self._cubes[id(cube)] = _CubeTruth(f"cube_{n}_{cube.color}", cube.color, cube)
            pos, orn = p.getBasePositionAndOrientation(cube.body, physicsClientId=w.client)
            truth.t.append(t)
            truth.pos.append(pos)
            truth.quat.append(orn)
        for key in [k for k in self._cubes if k not in present]:  # taken off the table
            truth = self._cubes.pop(key)
            truth.gone_t = t
            self._cubes_gone.append(truth)

    # ------------------------------------------------------------------ what happens
    def on_step(self, event: StepEvent) -> None:
        self._steps_t.append(event.time_s)
        self._steps_q.append(event.q)
        if event.step % self._every == 0:
            self._sample()

    def on_capture(self, frame: Frame, t: float) -> None:
        rr, rec = self.rr, self.rec
        self._at(t)
        T = self._T_base @ frame.T_camera_to_base
        rec.log("world/wrist_camera", rr.Transform3D(translation=T[:3, 3], quaternion=_quat_xyzw(T[:3, :3])))
        rec.log("world/wrist_camera", rr.Pinhole(image_from_camera=frame.camera.K,
                                                 resolution=[frame.camera.width, frame.camera.height],
                                                 image_plane_distance=0.05))
        rec.log("world/wrist_camera/image", rr.Image(frame.image).compress(jpeg_quality=JPEG_QUALITY))
        from wsort.sim.scene_camera_log import log_scene_camera

        log_scene_camera(rr, rec, self.world)  # the fixed camera's view at the same moment
        self.counts["captures"] += 1
        if self.vision is not None:
            from wsort.vision import detect

            self.on_detections(detect(frame.image, self.vision), t)

    def on_detections(self, detections: Sequence[Any], t: float) -> None:
        rr, rec, cell = self.rr, self.rec, self.world.cell
        self._at(t)
        colors = [_rgb(cell.colors[d.color]) if d.color in cell.colors else (255, 255, 255) for d in detections]
        sides = [math.sqrt(max(d.area_px, 1.0)) for d in detections]
        labels = [d.color + (f" ({d.table_xy[0]:.3f}, {d.table_xy[1]:.3f}) m" if d.table_xy is not None else "")
                  for d in detections]
        rec.log("world/wrist_camera/image/detections", rr.Boxes2D(
            centers=[(d.u, d.v) for d in detections], sizes=[(s, s) for s in sides], colors=colors, labels=labels))
        on_table = [(d, c) for d, c in zip(detections, colors, strict=True) if d.table_xy is not None]
        e = cell.cube.edge
        rec.log("world/belief/cubes", rr.Boxes3D(
            centers=[(d.table_xy[0], d.table_xy[1], e / 2) for d, _ in on_table], half_sizes=[(e / 2,) * 3] * len(on_table),
            rotation_axis_angles=[rr.RotationAxisAngle(axis=(0, 0, 1), degrees=d.yaw_deg) for d, _ in on_table],
            colors=[c for _, c in on_table], labels=[f"belief: {d.color}" for d, _ in on_table], fill_mode="majorwireframe"))
        matched: set[str] = set()
        for d, _ in on_table:
            xy = (float(d.table_xy[0]), float(d.table_xy[1]))
            track = self._track(d.color, xy, matched)
            if track is None:
                track = _Track(f"{d.color}_{1 + sum(tr.color == d.color for tr in self._tracks)}", d.color, xy)
                self._tracks.append(track)
                self._milestone(track, t, f"seen at ({xy[0]:.3f}, {xy[1]:.3f}) m")
            track.xy = xy
            matched.add(track.name)

    def _track(self, color: str, xy: tuple[float, float], exclude: frozenset[str] | set[str] = frozenset()) -> _Track | None:
        best, best_d = None, SAME_CUBE_M
        for tr in self._tracks:
            dist = math.hypot(tr.xy[0] - xy[0], tr.xy[1] - xy[1])
            if tr.color == color and tr.name not in exclude and dist <= best_d:
                best, best_d = tr, dist
        return best

    def _milestone(self, track: _Track, t: float, text: str) -> None:
        self._at(t)
        self.rec.log(f"cubes/{track.name}/milestones", self.rr.TextLog(f"{track.name}: {text}", level="INFO"))

    def on_execute(self, trajectory: Trajectory, t: float) -> None:
        self._moves.append(_Move(trajectory, t, len(self._steps_t)))

    def on_executed(self, result: ExecutionResult, t: float) -> None:
        if self._moves:
            self._moves[-1].i1, self._moves[-1].t1 = len(self._steps_t), t

    def on_tool(self, action: str, reading: ToolReading, t: float) -> None:
        self._sample()
        if action == "grip" and self._target is not None:
            self._milestone(self._target, t, "picked: the tool closed on it")

    def log_message(self, state: str, message: str, t: float, level: str = "INFO") -> None:
        """A text event of a run that has no state machine (calibration progress)."""
        self._at(t)
        self.rec.log("loop/events", self.rr.TextLog(f"[{state}] {message}", level=level))
        self.counts["events"] += 1
        if state != self._state:
            self.rec.log("loop/state", self.rr.TextLog(state, level="INFO"))
            self._state = state

    def on_event(self, event: Any, outcome: Any) -> None:
        super().on_event(event, outcome)
        self._sample()
        t, state = float(event.t), str(event.state)
        level = "WARN" if any(w in event.message for w in ("failed", "skipped", "lost", "disappeared")) else "INFO"
        self.log_message(state, str(event.message), t, level)
        picks = getattr(outcome, "picks", [])
        if len(picks) > self._picks_seen:  # a new pick attempt (results.yaml's ``picks``)
            self._picks_seen = len(picks)
            r = picks[-1]
            self._at(t)
            self.rec.log("loop/picks", self.rr.TextLog(f"pick {len(picks)}: {r.color} cube at ({r.xy[0]:.3f}, "
                                                       f"{r.xy[1]:.3f}) m, attempt {r.attempt}"))
            self.counts["picks"] += 1
            self._target = self._track(r.color, tuple(r.xy)) or _Track(f"{r.color}_{1 + len(self._tracks)}", r.color,
                                                                       tuple(r.xy))
            if self._target not in self._tracks:
                self._tracks.append(self._target)
            self._pick_verified = False
        if self._target is None or not picks:
            return
        r = picks[-1]
        if state == "verify_grasp" and not self._pick_verified:
            self._pick_verified = True
            self._milestone(self._target, t, "verified: held" if r.held else "grasp failed")
        elif state == "verify_place":
            pad = r.color
            self._milestone(self._target, t, f"placed on the {pad} pad" if r.placed else "lost on the way")
            self._target = None

    # ------------------------------------------------------------------ the end
    def _send_series(self) -> None:
        rr, rec = self.rr, self.rec
        if not self._steps_t:
            return
        t = np.asarray(self._steps_t)
        q = np.asarray(self._steps_q)
        dt = float(np.median(np.diff(t))) if len(t) > 1 else self.world.dt
        series = {"position": (t, q)}
        if len(t) > 1:
            series["velocity"] = (t[1:], np.diff(q, axis=0) / dt)
        if len(t) > 2:
            series["acceleration"] = (t[1:-1], np.diff(q, n=2, axis=0) / dt**2)
        limits = self._limits()
        ends = np.array([t[0], t[-1]])
        for quantity, (ts, vals) in series.items():
            idx = [rr.TimeColumn(TIMELINE, duration=ts)]
            lo, hi = limits[quantity]
            for j, name in enumerate(self.world.cell.robot.arm_joints):
                rec.send_columns(f"joints/{quantity}/{name}", indexes=idx, columns=rr.Scalars.columns(scalars=vals[:, j]))
                for which, v in (("lower", lo[j]), ("upper", hi[j])):
                    rec.send_columns(f"joints/{quantity}/{name}/{which}", indexes=[rr.TimeColumn(TIMELINE, duration=ends)],
                                     columns=rr.Scalars.columns(scalars=np.full(2, float(v))))

    def _send_poses(self) -> None:
        rr, rec = self.rr, self.rec
        if self._pose_t:
            idx = [rr.TimeColumn(TIMELINE, duration=np.asarray(self._pose_t))]
            pos, quat = np.asarray(self._link_pos), np.asarray(self._link_quat)
            for k, (_, name) in enumerate(self._links):
                rec.send_columns(f"world/robot/{name}", indexes=idx,
                                 columns=rr.Transform3D.columns(translation=pos[:, k], quaternion=quat[:, k]))
        e = self.world.cell.cube.edge
        for truth in [*self._cubes_gone, *self._cubes.values()]:
            ent = f"world/ground_truth/{truth.name}"
            rec.log(ent, rr.Boxes3D(half_sizes=[(e / 2,) * 3], colors=[_rgb(self.world.cell.colors[truth.color])],
                                    labels=[f"ground truth: {truth.color} (scoring only)"], fill_mode="solid"), static=True)
            rec.send_columns(ent, indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(truth.t))],
                             columns=rr.Transform3D.columns(translation=np.asarray(truth.pos), quaternion=np.asarray(truth.quat)))
            if truth.gone_t is not None:
                self._at(truth.gone_t)
                rec.log(ent, rr.Clear(recursive=False))

    def _send_paths(self) -> None:
        from wsort.sim.executor import _sample as sample_trajectory

        rr, rec, kin = self.rr, self.rec, self.world.kin
        q_steps = np.asarray(self._steps_q)
        R, o = self._T_base[:3, :3], self._T_base[:3, 3]
        for k, m in enumerate(self._moves):
            dur = m.trajectory.duration
            ts = np.append(np.arange(0.0, dur, 1.0 / POSE_RATE_HZ), dur)
            planned = kin.tool_positions(np.array([sample_trajectory(m.trajectory, float(s)) for s in ts])) @ R.T + o
            ent = f"world/paths/{k:03d}"
            self._at(m.t0)
            rec.log(f"{ent}/planned", rr.LineStrips3D([planned], colors=[(80, 160, 255)], radii=0.0015,
                                                      labels=[f"move {k + 1} planned"]))
            if m.i1 is not None and m.i1 > m.i0:
                qs = q_steps[m.i0:m.i1:self._every]
                executed = kin.tool_positions(np.vstack([qs, q_steps[m.i1 - 1]])) @ R.T + o
                self._at(m.t1 if m.t1 is not None else m.t0)
                rec.log(f"{ent}/executed", rr.LineStrips3D([executed], colors=[(255, 150, 40)], radii=0.001,
                                                           labels=[f"move {k + 1} executed"]))
        self.counts["moves"] = len(self._moves)

    def finish(self, result: Any = None) -> None:
        """Send the buffered poses, series and paths, the result, and move the file into place."""
        if self._closed:
            return
        try:
            self._send_poses()
            self._send_series()
            self._send_paths()
            if result is not None:
                from wsort.config import dump_yaml

                doc = {k: v for k, v in result.to_yaml().items() if k != "events"}
                self._at(self._steps_t[-1] if self._steps_t else self.world.time)
                self.rec.log("run/result", self.rr.TextDocument(f"```yaml\n{dump_yaml(doc)}```", media_type="text/markdown"))
            self.rec.flush()
            self.rec.disconnect()
        except BaseException:
            self.abort()
            raise
        self._commit()

    def fail(self, error: BaseException) -> None:
        """The run raised ``error``: keep the recording up to there (the most useful one to look at), with the
        error as its last event."""
        t = max(self._t_last, self._steps_t[-1] if self._steps_t else 0.0)
        self.log_message("error", f"{type(error).__name__}: {error}", t, level="ERROR")
        self.finish()

__all__ = ["INSTALL_HINT", "TIMELINE", "RerunRecorder", "import_rerun"]
