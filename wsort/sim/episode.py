"""One sorting run in the simulated cell, scored from physics: what ``wsort sort`` and each bench trial do."""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wsort.cell.observed import ObservedCell
from wsort.cell.watchdog import DEFAULT_COMMAND_TIMEOUT_S
from wsort.config import Cell, get_scenario, write_yaml
from wsort.sim.fates import CubeFate
from wsort.sim.faults import FaultRecord
from wsort.sim.observer import RunObservers
from wsort.sim.scoring import ContactAudit, CubeScore
from wsort.sim.task_bound import best_of, push_stops, task_best_bound
from wsort.sort.outcome import DEFAULT_MAX_PUSHES


@dataclass(frozen=True)
class SortResult:
    """The outcome of one run: the controller's account and physics' verdict.

    Attributes:
        success: Every cube ended on the pad of its colour (physics).
        task_time_s: Simulated time from the first motion to the last release [s].
        lower_bound_s: Sum over moves between gripper stops of the slowest joint's bang-bang time, plus the
            gripper's actuation time at each stop [s].
        wall_time_s: Real time of the run (world set-up to scoring) [s].
        picks: Pick attempts, retries included.
        detection_error_mm: Per cube of the first capture: detected table position vs ground truth [mm].
        planning_ms: Planning time of every move [ms].
        fates: What happened to each cube (:mod:`wsort.sim.fates`).
        faults: The faults injected (``--fault``).
    """

    scenario: str
    seed: int
    lighting: str
    success: bool
    task_time_s: float
    lower_bound_s: float
    wall_time_s: float
    sim_time_s: float
    velocity_limits: tuple[float, ...]
    acceleration_limits: tuple[float, ...]
    picks: int
    retries: int
    cubes: tuple[CubeScore, ...]
    detection_error_mm: tuple[float, ...]
    planning_ms: tuple[float, ...]
    skipped: tuple[str, ...] = ()
    collisions: tuple[str, ...] = ()
    max_velocity_ratio: float = 0.0
    max_acceleration_ratio: float = 0.0
    events: tuple[Any, ...] = field(default_factory=tuple, repr=False)
    lower_bound_best_s: float = math.nan
    lower_bound_search_s: float = math.nan  # the search's bound alone (see task_bound.best_of)
    deferrals: int = 0
    release_retries: int = 0  # times the tool did not let go at a release and was closed and opened again
    fates: tuple[CubeFate, ...] = ()  # one per cube, in the order of ``cubes``
    faults: tuple[FaultRecord, ...] = ()  # the faults injected, as injected (scoring's view)
    stopped: str | None = None  # why the run ended early (the cell stopped or did not answer), else None
    pick_order: tuple[dict[str, Any], ...] = ()  # each pick: what was seen (shape, apparent radius, height)
    stacked_at_start: int | None = None  # a pile: objects resting on others at the start (ground truth)
    knocked_out: tuple[str, ...] = ()  # a pile: objects that left its container unheld (ground truth)
    rules: str | None = None  # the rules.yaml sorted by (None: the cell's pads)
    on_unknown: str = "skip"  # what the loop did with an object no rule covers
    unknown: tuple[str, ...] = ()  # the objects no rule covers, as the loop saw them (colour, shape, table xy)
    pushes: tuple[dict[str, Any], ...] = ()  # every singulation push (see _push_yaml)

    @property
    def sorted_count(self) -> int:
        return sum(c.sorted for c in self.cubes)

    @property
    def ratio(self) -> float:
        return self.task_time_s / self.lower_bound_s if self.lower_bound_s > 0 else math.nan

    @property
    def ratio_best(self) -> float:
        """Task time over the best lower bound of the task (the headline figure)."""
        ok = math.isfinite(self.lower_bound_best_s) and self.lower_bound_best_s > 0
        return self.task_time_s / self.lower_bound_best_s if ok else math.nan

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.nan

    def to_yaml(self) -> dict[str, Any]:
        return {
            "version": 1,
            "scenario": self.scenario,
            "seed": self.seed,
            "lighting": self.lighting,
            "success": self.success,
            "task_time_s": round(self.task_time_s, 4),
            "lower_bound_best_s": round(self.lower_bound_best_s, 4) if math.isfinite(self.lower_bound_best_s) else None,
            "lower_bound_search_s": (round(self.lower_bound_search_s, 4) if math.isfinite(self.lower_bound_search_s)
                                     else None),
            "ratio_best": round(self.ratio_best, 4) if math.isfinite(self.ratio_best) else None,
            "lower_bound_s": round(self.lower_bound_s, 4),
            "ratio": round(self.ratio, 4) if math.isfinite(self.ratio) else None,
            "wall_time_s": round(self.wall_time_s, 3),
            "limits": {"velocity": list(self.velocity_limits), "acceleration": list(self.acceleration_limits)},
            "picks": self.picks,
            "retries": self.retries,
            "deferrals": self.deferrals,
            "release_retries": self.release_retries,
            "pushes": list(self.pushes),
            "cubes": [{"color": c.color, "start": [round(v, 4) for v in c.start], "final": [round(v, 4) for v in c.final],
                       "pad": c.pad, "sorted": c.sorted, **_fate_yaml(f)}
                      for c, f in itertools.zip_longest(self.cubes, self.fates[:len(self.cubes)])],
            "skipped": list(self.skipped),
            "rules": self.rules,
            "on_unknown": self.on_unknown,
            "unknown": list(self.unknown),
            "faults": [{"name": r.name, "t": r.t, "detail": r.detail} for r in self.faults],
            "stopped": self.stopped,
            "pick_order": list(self.pick_order),
            **({} if self.stacked_at_start is None else {"pile": {"stacked_at_start": self.stacked_at_start,
                                                                    "knocked_out": list(self.knocked_out)}}),
            "collisions": list(self.collisions),
            # measured from the joint log (finite differences of measured positions), worst joint and sample
            "max_velocity_ratio": round(self.max_velocity_ratio, 4),
            "max_acceleration_ratio": round(self.max_acceleration_ratio, 4),
            "detection_error_mm": [round(e, 3) for e in self.detection_error_mm],
            "planning_ms": [round(t, 2) for t in self.planning_ms],
            "events": [{"t": round(e.t, 3), "state": e.state, "message": e.message} for e in self.events],
        }

    def write(self, path: str | Path) -> Path:
        return write_yaml(path, self.to_yaml(), header="wsort sort: results of one run (physics-scored)")


def run_sort(cell: Cell, scenario: str = "ABC", *, seed: int = 0, cubes: int | None = None, lighting: str = "neutral",
             vision_path: str | Path | None = None, calibration_path: str | Path | None = None,
             planner: Any = None, log_path: str | Path | None = None, video_path: str | Path | None = None,
             on_event: Callable[[Any], None] | None = None, after_capture: Callable[[Any], None] | None = None,
             vision: Any = None, calibration: Any = None, on_log: Callable[[Any], None] | None = None,
             wrap_cell: Callable[[Any], Any] | None = None, rerun_path: str | Path | None = None,
             keep_rerun: Callable[[SortResult], bool] | None = None, faults: str | Sequence[str] | None = None,
             command_timeout_s: float | None = DEFAULT_COMMAND_TIMEOUT_S, rules: Any = None,
             rules_path: str | Path | None = None, on_unknown: str = "skip", max_pushes: int = DEFAULT_MAX_PUSHES
             ) -> SortResult:
    """Populate the cell with a scenario, run the sorting loop to the end and score it from physics.

    Args:
        planner: :class:`~wsort.motion.planner.PlannerOptions` (e.g. a baseline), or ``None``.
        log_path: Write the joint log CSV there.
        video_path: Record an MP4 of the run there (scene camera with a wrist-camera inset).
        on_event: Called with every state-machine event.
        after_capture: Test hook, called with the world after the first capture (e.g. to move a cube).
        vision: A loaded :class:`~wsort.vision.VisionConfig`, instead of reading ``vision_path``.
        calibration: A loaded :class:`~wsort.calibration.Calibration`, instead of reading ``calibration_path``
            (``calibration_path`` then only names it in messages).
        on_log: Called with the run's :class:`~wsort.cell.JointLog` at the end (a bench trial sends it back).
        wrap_cell: Called with the simulated cell before the run; the loop drives the cell it returns (e.g. a
            :class:`~wsort.ros.RecordingCell` that keeps every command for ``--trajectory-out``).
        rerun_path: Record the run to this Rerun ``.rrd`` file (:mod:`wsort.sim.recording`; needs ``wsort[viz]``).
            A run that raises keeps its recording up to the error; an interrupted one (Ctrl-C) writes none.
        keep_rerun: Keep the recording only when this returns true for the result (e.g. ``lambda r: not
            r.success``: failed runs only); ``None``: always.
        faults: Faults to inject (``"slip,bump"`` or names, :data:`wsort.sim.faults.FAULTS`): the loop drives a
            :class:`~wsort.sim.faults.FaultyCell` around the simulated cell.
        command_timeout_s: Real time [s] a cell command may take before the loop stops the cell (``None``: none).
        rules: The sorting rule (a loaded :class:`~wsort.config.rules.Rules` or a rules.yaml path): sort by it
            instead of the cell's pads (each object into its rule's box or bin; success: every object a rule covers
            rests inside its place).
        rules_path: Where ``rules`` was read from (named in results.yaml).
        on_unknown: ``skip`` (reported) or ``stop`` at an object no rule covers.
        max_pushes: Singulation pushes the loop may make (0: none; blocked cubes are then skipped).

    Raises:
        InputError: An unknown fault name.
    """
    from wsort.calibration import check_valid_for, load_calibration
    from wsort.resources import calib_path
    from wsort.sim import SimWorld
    from wsort.sim.cell import SimCell
    from wsort.sim.faults import FaultyCell, parse_faults
    from wsort.sim.scoring import score
    from wsort.sort.controller import SortController, SortOptions
    from wsort.sort.placing import Placing
    from wsort.vision import load_vision

    t0 = time.perf_counter()
    if rules is not None and not hasattr(rules, "target_for"):  # a rules.yaml path
        from wsort.config.rules import load_rules

        rules_path = rules_path if rules_path is not None else rules
        rules = load_rules(rules, tuple(cell.colors))
    placing = Placing.of(cell, rules, on_unknown)  # type: ignore[arg-type]
    fault_names = parse_faults(faults)
    scn = get_scenario(cell, scenario)
    if scn.mode == "teach":  # a teaching scene: its containers instead of the pads, sorted by the taught rules
        from wsort.errors import InputError
        from wsort.sim.teach_scene import scene_cell

        if rules is None:
            raise InputError(f"--scenario {scenario}: a teaching scene has no pads; sort it by its rules (--rules, "
                             "which wsort teach writes)")
        cell = scene_cell(cell, scn)
    placing = Placing.of(cell, rules, on_unknown)  # type: ignore[arg-type]
    if vision is None:
        vision = load_vision(vision_path if vision_path is not None else calib_path("vision.yaml"))
    cal_path = calibration_path if calibration_path is not None else calib_path(cell.calibration_name)
    cal = calibration if calibration is not None else load_calibration(cal_path)
    containers = tuple(cell.containers[n] for n in scn.containers)
    pile_box = cell.containers[scn.container] if scn.container is not None else None
    # objects of other kinds, or containers: scored as resting inside their place (a ball in a bin); plain cubes
    # as resting upright on their pad or rule's mat (wsort.sim.scoring)
    by_kind = not placing.from_pads and (any(k != "cube" for k in scn.kinds) or bool(containers)
                                         or any(c.kind != "cube" for c in scn.cubes))
    with SimWorld(cell, lighting, scn, seed=seed, cubes=cubes) as world, _observers(
            world, video_path, rerun_path, f"sort {scenario} seed {seed}",
            {"scenario": scenario, "seed": seed, "lighting": lighting, "robot": cell.robot.name}) as observers:
        from wsort.sim.pile import stacked
        from wsort.sim.places import PileAudit, score_by_rules, settle

        audit = ContactAudit(world)
        pile_audit = PileAudit(world, pile_box) if pile_box is not None else None
        stacked_at_start = len(stacked(world)) if scn.mode == "pile" else None
        faulty: FaultyCell | None = None

        def on_step(ev: Any) -> None:
            if faulty is not None:
                faulty.on_step(ev)
            audit(ev)
            if pile_audit is not None:
                pile_audit(ev)
            for o in observers:
                o.on_step(ev)

        sim = SimCell(world, on_step=on_step)
        if fault_names:
            faulty = FaultyCell(sim, world, fault_names, seed=seed)
        q_capture = world.capture_configuration()
        check_valid_for(cal, q_capture, cal_path, robot=cell.robot.name)  # a pixel -> table map holds only at its capture pose
        world.set_arm(q_capture)  # the run starts at the capture pose (set-up, not timed)
        world.tool.reset()
        t_start = world.time
        starts = {id(c): world.cube_pose(c)[0] for c in world.cubes}
        yaws: dict[int, float] = {}  # per pushed cube: its yaw after the last push (ground truth)
        first_capture: list[Any] = []

        pushed: list[tuple[Any, tuple[float, float]]] = []  # per push: the cube pushed (ground truth), where it ended

        def event_hook(ev: Any) -> None:
            if ev.state == "capture" and ev.message == "image taken" and not first_capture:
                first_capture.append(True)
                if after_capture is not None:
                    after_capture(world)
            if ev.state == "push" and len(pushed) < len(ctl.outcome.pushes):  # scoring: which cube it is
                rec = ctl.outcome.pushes[len(pushed)]
                cube = _nearest_cube(world, rec.color, rec.xy)
                pushed.append((cube, rec.xy))
                if cube is not None:
                    audit.begin_push(cube.body)
            if ev.state == "capture" and ev.message == "image taken" and pushed and audit.pushing:
                audit.end_push()
                cube = pushed[-1][0]
                if cube is not None:
                    (x, y, _), yaws[id(cube)] = world.cube_pose(cube)
                    pushed[-1] = (cube, (float(x), float(y)))
            for o in observers:
                o.on_event(ev, ctl.outcome)
            if on_event is not None:
                on_event(ev)

        iface: Any = faulty if faulty is not None else sim
        if observers:
            iface = ObservedCell(iface, observers)
        if wrap_cell is not None:
            iface = wrap_cell(iface)
        from wsort.config import Box2D

        area = None if pile_box is None else Box2D(
            (pile_box.center[0] - pile_box.size[0] / 2, pile_box.center[0] + pile_box.size[0] / 2),
            (pile_box.center[1] - pile_box.size[1] / 2, pile_box.center[1] + pile_box.size[1] / 2))
        ctl = SortController(cell, iface, vision, cal, SortOptions(planner=planner, command_timeout_s=command_timeout_s,
                                                                   watch_xy=watch_point(scn), max_pushes=max_pushes),
                             on_state=event_hook, placing=placing, containers=containers, pick_area=area)
        outcome = ctl.run()  # on an exception, the observers end (fail or abort) as the with block exits
        if by_kind:
            settle(world)  # objects dropped into bins may still roll: score them at rest
        scores = score_by_rules(world, placing) if by_kind else score(world, placing)
        if world.layout is not None:  # in the container the demonstrator used for its colour, too
            from wsort.sim.scoring import in_taught_containers

            scores = in_taught_containers(world, scores)
        shapes = [c.shape for c in world.cubes]
        records = tuple(faulty.records) if faulty is not None else ()
        removed = list(faulty.removed) if faulty is not None else []
        scores += [CubeScore(c.color, (c.placement.x, c.placement.y, cell.cube.edge / 2), last, None, False, None)
                   for c, last in removed]
        fates = _fates(world, outcome, records, removed, starts, q_capture, pushed)
        sim_time = world.time - t_start
        # detection error of the first capture: each detection against the nearest cube of its colour at the start
        det_err: list[float] = []
        if outcome.detections:
            for d in outcome.detections[0]:
                cands = [np.linalg.norm(starts[id(c)][:2] - np.asarray(d.table_xy)) for c in world.cubes
                         if c.color == d.color and id(c) in starts and d.table_xy is not None]
                if cands:
                    det_err.append(1000 * float(min(cands)))
        if log_path is not None:
            sim.robot.log.write_csv(log_path)
        if on_log is not None:
            on_log(sim.robot.log)
        v_ratio, a_ratio = _limit_ratios(sim.robot.log, cell)
    lb = ctl.lower_bound_s()
    plain = not by_kind and scn.mode != "pile"
    search = task_best_bound(cell, scn, seed, cubes, q_capture, placing, ctl.viewing_configurations(),
                             push_stops(outcome.pushes, pushed, starts, yaws)) if plain else math.nan
    picks = len(outcome.picks)
    # by rules: every object a rule covers sorted (the others are skipped and reported, or stopped the run)
    shapes += ["cube"] * (len(scores) - len(shapes))  # (the sequential scenario's cubes never seen, the vanished)
    scored = scores if placing.from_pads else [c for c, sh in zip(scores, shapes, strict=True)
                                               if placing.target(c.color, sh) is not None]
    best = best_of(search, lb, bool(scored) and all(c.sorted for c in scored))
    result = SortResult(
        scenario=scenario, seed=seed, lighting=lighting, success=bool(scored) and all(c.sorted for c in scored),
        task_time_s=outcome.task_time_s, lower_bound_s=lb, wall_time_s=time.perf_counter() - t0, sim_time_s=sim_time,
        velocity_limits=cell.limits.velocity, acceleration_limits=cell.limits.acceleration, picks=picks,
        retries=sum(1 for r in outcome.picks if r.attempt > 1),
        cubes=tuple(scores), detection_error_mm=tuple(det_err), planning_ms=tuple(1000 * t for t in outcome.planning_s),
        skipped=tuple(outcome.skipped), collisions=tuple(audit.summary), max_velocity_ratio=v_ratio,
        max_acceleration_ratio=a_ratio, events=tuple(outcome.events), lower_bound_best_s=best,
        lower_bound_search_s=search, fates=tuple(fates), faults=records,
        deferrals=outcome.deferrals, release_retries=outcome.release_retries, pushes=tuple(_push_yaml(r, t) for r, t in zip(outcome.pushes, pushed, strict=False)),
        stopped=outcome.stopped, rules=None if placing.from_pads else str(rules_path or "rules"),
        on_unknown=on_unknown, unknown=tuple(outcome.unknown), pick_order=tuple(_pick_yaml(r) for r in outcome.picks),
        stacked_at_start=stacked_at_start, knocked_out=tuple(pile_audit.knocked) if pile_audit is not None else ())
    observers.finish(result, None if keep_rerun is None else lambda o, r: o.kind != "rerun" or keep_rerun(r))
    return result


def _push_yaml(rec: Any, truth: tuple[Any, tuple[float, float]]) -> dict[str, Any]:
    """One push for results.yaml: the loop's account (detected, planned, re-detected) and physics' end."""
    def xy(v: Sequence[float] | None) -> list[float] | None:
        return None if v is None else [round(float(c), 4) for c in v]

    return {"color": rec.color, "from": xy(rec.xy), "to_planned": xy(rec.to_planned), "to_measured": xy(rec.to_measured),
            "to_physics": xy(truth[1]) if truth[0] is not None else None, "direction_deg": round(rec.direction_deg, 1),
            "distance_mm": round(1000 * rec.distance_m, 1), "duration_s": round(sum(m.duration_s for m in rec.moves), 4)}


def _nearest_cube(world: Any, color: str, xy: Sequence[float]) -> Any:
    """Ground truth (scoring): the world's cube of ``color`` nearest ``xy`` [m] on the table, or ``None``."""
    mine = [c for c in world.cubes if c.color == color]
    if not mine:
        return None
    return min(mine, key=lambda c: float(np.hypot(*(world.cube_pose(c)[0][:2] - np.asarray(xy)))))


def _observers(world: Any, video_path: str | Path | None, rerun_path: str | Path | None, title: str,
               info: dict[str, Any]) -> RunObservers:
    """The run's recordings: the demo video and the Rerun recording (each only when asked for)."""
    out = RunObservers()
    try:
        if rerun_path is not None:
            from wsort.sim.recording import RerunRecorder

            out.append(RerunRecorder(world, rerun_path, title, info))
        if video_path is not None:
            from wsort.sim.video import VideoRecorder

            out.append(VideoRecorder(world, video_path))
    except BaseException:
        for o in out:
            o.abort()
        raise
    return out


def watch_point(scenario: Any) -> tuple[float, float] | None:
    """Where a sequential scenario's cubes appear, when they all appear at one point (the course's E): part of
    the task's definition, as the course states it, not the simulator's state."""
    if scenario.mode != "sequential" or not scenario.cubes:
        return None
    points = {(round(c.x, 9), round(c.y, 9)) for c in scenario.cubes}
    return next(iter(points)) if len(points) == 1 else None


def _pick_yaml(r: Any) -> dict[str, Any]:
    """One pick as results.yaml reports it: what the camera saw of the object and where it went."""
    return {"color": r.color, "shape": r.shape, "xy": [round(v, 4) for v in r.xy],
            "apparent_size_px": round(r.size_px, 2),
            "height_m": None if r.height_m is None else round(r.height_m, 4),
            "place": r.place, "attempt": r.attempt, "held": r.held, "placed": r.placed}


def _fate_yaml(f: CubeFate | None) -> dict[str, Any]:
    if f is None:
        return {}
    return {"fate": f.fate, "summary": f.summary, "detail": f.detail, "picks": f.picks, "deferrals": f.deferrals,
            "pushes": f.pushes, "faults": list(f.faults)}


def _fates(world: Any, outcome: Any, records: Sequence[FaultRecord], removed: Sequence[tuple[Any, Any]],
           starts: dict[int, np.ndarray], q_capture: np.ndarray,
           pushed: Sequence[tuple[Any, tuple[float, float]]] = ()) -> list[CubeFate]:
    """Each cube's fate (scoring: ground truth joined with the loop's records and the faults), in score order:
    the world's cubes, the sequential scenario's cubes that never appeared, then the cubes that vanished."""
    from wsort.sim.fates import cube_fate
    from wsort.sim.scoring import cube_on_pad

    picks = [(r.color, r.xy, r.held, r.placed) for r in outcome.picks]
    T_camera_to_base = world.kin.T_camera_to_base(q_capture)
    top = world.cell.cube.edge

    def fate(cube: Any, pad: str | None, vanished: bool) -> CubeFate:
        start = starts.get(id(cube))
        xy0 = (cube.placement.x, cube.placement.y) if start is None else (float(start[0]), float(start[1]))
        pixel = world.camera.project(np.array([[xy0[0], xy0[1], top]]), T_camera_to_base, distort=True)[0]
        places = [(cube.placement.x, cube.placement.y)] + ([] if start is None else [(float(start[0]), float(start[1]))])
        mine = [r for r in records if r.body == cube.body]
        places += [r.xy for r in mine if r.xy is not None]
        moves = [xy for c, xy in pushed if c is cube]
        return cube_fate(cube.color, places + moves, pad, vanished=vanished, picks=picks, skips=outcome.skips,
                         losses=outcome.losses, faults=[(r.name, r.detail) for r in mine], stopped=outcome.stopped,
                         pixel=(float(pixel[0]), float(pixel[1])), deferred=outcome.deferred, pushes=len(moves))

    out = [fate(c, cube_on_pad(world, c), False) for c in world.cubes]
    out += [CubeFate("not_seen", "it never appeared (the run ended first)", 0) for _ in world.pending_placements]
    out += [fate(c, None, True) for c, _ in removed]
    return out


def _limit_ratios(log: Any, cell: Cell) -> tuple[float, float]:
    """Worst |qd| / vmax and |qdd| / amax over the executed log (measured positions, finite differences)."""
    if len(log) < 3:
        return 0.0, 0.0
    qd, qdd = log.finite_differences()
    v = float(np.max(np.abs(qd) / np.asarray(cell.limits.velocity)))
    a = float(np.max(np.abs(qdd) / np.asarray(cell.limits.acceleration)))
    return v, a
