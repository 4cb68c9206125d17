"""One bench trial: its :class:`TrialResult`, and the trial functions that produce one.

A trial function is ``(trial, settings) -> TrialResult``; it must be a module-level function so that it can be
sent to a worker process. :func:`run_trial` is the real one (a physics-scored :func:`~wsort.sim.episode.run_sort`);
:func:`synthetic_trial` is a deterministic stand-in without physics, for tests and for checking the outputs.
"""

from __future__ import annotations

import hashlib
import math
import statistics
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from wsort.bench.faults import Fault, faults_from_env
from wsort.bench.inputs import InputFile
from wsort.bench.spec import DEFAULT_ROBOT, Trial

if TYPE_CHECKING:
    from wsort.sim.episode import SortResult


@dataclass(frozen=True)
class TrialSettings:
    """What every trial of a bench shares, sent to each worker with the trials: data, not local paths.

    Attributes:
        cell: The cell file's contents (``None``: the data/cell.yaml shipped with wsort on the worker).
        vision: The HSV thresholds' contents (``None``: the worker's calib/vision.yaml).
        calibration: The calibration's contents (``None``: the worker's calib/calibration.yaml).
        cubes: Cube count of the random scenario (``None``: the scenario's own).
        log_trial: The trial whose joint log comes back with its result (for the joint-velocity plot), or ``None``.
        faults: Injected faults (:mod:`wsort.bench.faults`); ``None``: those of ``WSORT_BENCH_INJECT_FAULT`` where
            the bench starts (:func:`~wsort.bench.runner.run_trials` reads it there).
    """

    cell: InputFile | None = None
    vision: InputFile | None = None
    calibration: InputFile | None = None
    cubes: int | None = None
    log_trial: Trial | None = None
    faults: tuple[Fault, ...] | None = None
    calibration_for_any_robot: bool = False  # --calib was given: use it whatever the trial's robot
    rerun_dir: Path | None = None  # a Rerun recording of each trial into this folder (bench --rerun DIR)
    rerun_failed: bool = False  # keep only the failed trials' recordings (bench --rerun-failed)
    command_timeout_s: float | None = None  # [s] real time a cell command may take (bench --command-timeout); None: the loop's

    @classmethod
    def from_files(cls, *, cell_path: Path | None = None, vision_path: Path | None = None,
                   calibration_path: Path | None = None, cubes: int | None = None,
                   log_trial: Trial | None = None) -> TrialSettings:
        """Read the input files here, defaults included (data/cell.yaml, calib/vision.yaml, calib/calibration.yaml).

        Raises:
            InputError: A file cannot be read; names the option (``--cell``, ``--vision``, ``--calib``).
        """
        from wsort.resources import calib_path, data_path

        return cls(cell=InputFile.read(cell_path or data_path("cell.yaml"), "--cell"),
                   vision=InputFile.read(vision_path or calib_path("vision.yaml"), "--vision"),
                   calibration=InputFile.read(calibration_path or calib_path("calibration.yaml"), "--calib"),
                   cubes=cubes, log_trial=log_trial, faults=faults_from_env())

    def digests(self) -> dict[str, str | None]:
        """SHA-256 of each input file's contents (``None`` where not given)."""
        return {"cell": self.cell.digest if self.cell else None, "vision": self.vision.digest if self.vision else None,
                "calibration": self.calibration.digest if self.calibration else None}


@dataclass(frozen=True)
class TrialResult:
    """The figures of one trial. Times in simulated seconds unless named ``wall``.

    Deterministic figures (identical for any ``--jobs``) come first; the wall-clock ones last.

    Attributes:
        trial: What ran.
        success: Every cube ended on the pad of its colour (physics); ``False`` when the trial crashed.
        sorted_count: Cubes on the pad of their colour at the end.
        cube_count: Cubes in the scene.
        task_time_s: Simulated time from the first motion to the last release [s] (``nan`` if crashed).
        lower_bound_s: Per-joint bang-bang time between the run's gripper stops, plus actuation [s].
        lower_bound_best_s: The task's best lower bound, over every choice of stops (:mod:`wsort.motion.best_bound`),
            or the bound of the run's own stops where that is lower (:func:`~wsort.sim.task_bound.best_of`) [s].
        lower_bound_search_s: The search's bound alone [s].
        picks: Pick attempts, retries included.
        retries: Pick attempts after the first at a cube.
        detection_error_mm: Per cube of the first capture: detected table position vs ground truth [mm].
        sim_time_s: Simulated time of the whole run [s].
        collisions: Contacts of the arm with anything but the gripped cube (physics audit).
        max_velocity_ratio: Worst measured |qd| / vmax over the joint log.
        max_acceleration_ratio: Worst measured |qdd| / amax over the joint log.
        error: ``"ExceptionType: message"`` if the trial crashed, else ``None``.
        deferrals: Picks the loop put behind the others (no path then).
        release_retries: Releases at which the tool did not let go and was closed and opened again.
        pushes: Singulation pushes the loop made.
        fates: Per cube, its story (:attr:`~wsort.sim.fates.CubeFate.summary`: ``sorted``, ``pushed then
            sorted``, ``skipped: <why>``, ...), one per cube of the scene.
        faults_injected: The faults the simulated cell injected (``bench --fault``), ``"name: what was done"``.
        wall_time_s: Real time of the trial [s] (wall clock).
        planning_ms: Planning time of every move [ms] (wall clock).
        worker_pid: Process that ran the trial.
        worker: ``host:pid`` of the process that ran the trial (a cluster has many hosts).
        joint_log_csv: The joint log (CSV text of :meth:`~wsort.cell.JointLog.to_csv`) of the trial named by
            :attr:`TrialSettings.log_trial`, else ``None``.
    """

    trial: Trial
    success: bool
    sorted_count: int = 0
    cube_count: int = 0
    task_time_s: float = math.nan
    lower_bound_s: float = math.nan
    lower_bound_best_s: float = math.nan
    lower_bound_search_s: float = math.nan
    picks: int = 0
    retries: int = 0
    detection_error_mm: tuple[float, ...] = ()
    sim_time_s: float = 0.0
    skipped: tuple[str, ...] = ()
    collisions: tuple[str, ...] = ()
    max_velocity_ratio: float = 0.0  # 0 when the trial kept no joint log (synthetic)
    max_acceleration_ratio: float = 0.0
    error: str | None = None
    deferrals: int = 0
    release_retries: int = 0
    pushes: int = 0
    fates: tuple[str, ...] = ()
    faults_injected: tuple[str, ...] = ()
    wall_time_s: float = field(default=0.0, compare=False)
    planning_ms: tuple[float, ...] = field(default=(), compare=False)
    worker_pid: int = field(default=0, compare=False)
    worker: str = field(default="", compare=False)
    joint_log_csv: str | None = field(default=None, compare=False, repr=False)

    @property
    def failed(self) -> bool:
        """Crashed, or not every cube sorted."""
        return self.error is not None or not self.success

    @property
    def ratio(self) -> float:
        """Task time over lower bound (``nan`` if either is missing)."""
        ok = math.isfinite(self.task_time_s) and math.isfinite(self.lower_bound_s) and self.lower_bound_s > 0
        return self.task_time_s / self.lower_bound_s if ok else math.nan

    @property
    def ratio_best(self) -> float:
        """Task time over the task's best lower bound (the headline figure; ``nan`` if either is missing)."""
        ok = math.isfinite(self.task_time_s) and math.isfinite(self.lower_bound_best_s) and self.lower_bound_best_s > 0
        return self.task_time_s / self.lower_bound_best_s if ok else math.nan

    @property
    def real_time_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.nan

    @property
    def planning_ms_per_pick(self) -> float:
        """Planning time of the run divided by its picks [ms] (wall clock; ``nan`` without picks)."""
        return sum(self.planning_ms) / self.picks if self.picks else math.nan

    @property
    def detection_error_mean_mm(self) -> float:
        return statistics.fmean(self.detection_error_mm) if self.detection_error_mm else math.nan

    @property
    def detection_error_max_mm(self) -> float:
        return max(self.detection_error_mm) if self.detection_error_mm else math.nan

    @classmethod
    def crashed(cls, trial: Trial, error: BaseException | str, wall_time_s: float = 0.0, worker_pid: int = 0) -> TrialResult:
        """A failed result for a trial that raised ``error``."""
        text = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
        return cls(trial=trial, success=False, error=text, wall_time_s=wall_time_s, worker_pid=worker_pid)

    @classmethod
    def from_sort_result(cls, trial: Trial, res: SortResult) -> TrialResult:
        """The figures of a :class:`~wsort.sim.episode.SortResult`."""
        return cls(trial=trial, success=bool(res.success), sorted_count=res.sorted_count, cube_count=len(res.cubes),
                   task_time_s=float(res.task_time_s), lower_bound_s=float(res.lower_bound_s),
                   lower_bound_best_s=float(res.lower_bound_best_s),
                   lower_bound_search_s=float(res.lower_bound_search_s), picks=res.picks,
                   retries=res.retries, detection_error_mm=tuple(float(e) for e in res.detection_error_mm),
                   sim_time_s=float(res.sim_time_s), skipped=tuple(res.skipped), collisions=tuple(res.collisions),
                   max_velocity_ratio=float(res.max_velocity_ratio),
                   max_acceleration_ratio=float(res.max_acceleration_ratio), deferrals=res.deferrals,
                   release_retries=res.release_retries,
                   pushes=len(res.pushes), fates=tuple(f.summary for f in res.fates),
                   faults_injected=tuple(f"{r.name}: {r.detail}" for r in res.faults), wall_time_s=float(res.wall_time_s),
                   planning_ms=tuple(float(t) for t in res.planning_ms))

    def to_yaml(self) -> dict[str, Any]:
        """Plain data: deterministic figures, then the wall-clock ones under ``wall``."""
        return {
            "scenario": self.trial.scenario, "seed": self.trial.seed, "lighting": self.trial.lighting,
            "planner": self.trial.planner, "robot": self.trial.robot, "success": self.success, "sorted": self.sorted_count,
            "cubes": self.cube_count, "task_time_s": rounded(self.task_time_s, 4), "lower_bound_s": rounded(self.lower_bound_s, 4),
            "ratio": rounded(self.ratio, 4), "lower_bound_best_s": rounded(self.lower_bound_best_s, 4),
            "ratio_best": rounded(self.ratio_best, 4), "lower_bound_search_s": rounded(self.lower_bound_search_s, 4),
            "picks": self.picks, "retries": self.retries,
            "detection_error_mm": {"mean": rounded(self.detection_error_mean_mm, 3), "max": rounded(self.detection_error_max_mm, 3)},
            "sim_time_s": rounded(self.sim_time_s, 4), "skipped": list(self.skipped),
            "collisions": list(self.collisions), "max_velocity_ratio": rounded(self.max_velocity_ratio, 4),
            "max_acceleration_ratio": rounded(self.max_acceleration_ratio, 4), "error": self.error,
            "deferrals": self.deferrals, "release_retries": self.release_retries, "pushes": self.pushes, "fates": list(self.fates),
            **({"faults": list(self.trial.faults), "faults_injected": list(self.faults_injected)} if self.trial.faults else {}),
            "wall": {"wall_time_s": rounded(self.wall_time_s, 3), "real_time_factor": rounded(self.real_time_factor, 3),
                     "planning_ms_per_pick": rounded(self.planning_ms_per_pick, 2),
                     "planning_ms_max": rounded(max(self.planning_ms), 2) if self.planning_ms else None},
        }


TrialFn = Callable[[Trial, TrialSettings], TrialResult]


def run_trial(trial: Trial, settings: TrialSettings) -> TrialResult:
    """The real trial: :func:`~wsort.sim.episode.run_sort` in this process's own headless PyBullet client.

    The input files are loaded from the contents the settings carry (:func:`~wsort.bench.inputs.load_inputs`).
    """
    import dataclasses

    from wsort.bench.inputs import load_inputs
    from wsort.config import load_cell
    from wsort.motion.baselines import planner_options
    from wsort.sim.episode import run_sort

    inputs = load_inputs(settings.cell, settings.vision, settings.calibration)
    cell = inputs.cell if inputs.cell is not None else load_cell()
    calibration, calibration_path = inputs.calibration, settings.calibration.name if settings.calibration else None
    if trial.robot != cell.robot.name:  # another robot: its own calibration, shipped with wsort where it runs
        cell = cell.with_robot(trial.robot)
        if not settings.calibration_for_any_robot:
            calibration, calibration_path = None, None
    logs: list[str] = []
    from wsort.cell.watchdog import DEFAULT_COMMAND_TIMEOUT_S

    command_timeout_s = DEFAULT_COMMAND_TIMEOUT_S if settings.command_timeout_s is None else settings.command_timeout_s
    res = run_sort(cell, trial.scenario, seed=trial.seed, cubes=settings.cubes, lighting=trial.lighting,
                   vision=inputs.vision, calibration=calibration, calibration_path=calibration_path,
                   planner=planner_options(trial.planner), faults=trial.faults or None,
                   on_log=(lambda log: logs.append(log.to_csv())) if settings.log_trial == trial else None,
                   rerun_path=None if settings.rerun_dir is None else settings.rerun_dir / rerun_name(trial),
                   keep_rerun=(lambda r: not r.success) if settings.rerun_failed else None,
                   command_timeout_s=command_timeout_s)
    result = TrialResult.from_sort_result(trial, res)
    return dataclasses.replace(result, joint_log_csv=logs[0]) if logs else result


def rerun_name(trial: Trial) -> str:
    """The file name of a trial's Rerun recording: ``ABC-s0-neutral-wsort[-robot].rrd``."""
    tail = "" if trial.robot == DEFAULT_ROBOT else f"-{trial.robot}"
    return f"{trial.scenario}-s{trial.seed}-{trial.lighting}-{trial.planner}{tail}.rrd"


SYNTHETIC_SLOWDOWN = {"wsort": 1.25, "stop-and-go": 1.9, "moveit-defaults": 14.0}  # task time / lower bound


def synthetic_trial(trial: Trial, settings: TrialSettings) -> TrialResult:
    """A deterministic stand-in for :func:`run_trial` without physics: figures from a hash of the trial.

    For tests and for checking the bench's outputs (``wsort bench --dry-run``); the lower bound depends on
    scenario and seed only, like a real one, and each planner's slowdown on it is :data:`SYNTHETIC_SLOWDOWN`.
    """
    def unit(*key: object) -> float:  # a uniform number in [0, 1) from the key, stable across processes
        digest = hashlib.sha256(repr(key).encode()).digest()
        return int.from_bytes(digest[:8], "big") / 2**64

    cubes = settings.cubes or 3
    lb = 4.0 * cubes * (0.8 + 0.4 * unit(trial.scenario, trial.seed))
    task = lb * SYNTHETIC_SLOWDOWN.get(trial.planner, 1.0) * (1.0 + 0.1 * unit(*_key(trial)))
    return TrialResult(trial=trial, success=True, sorted_count=cubes, cube_count=cubes, task_time_s=task,
                       lower_bound_s=lb, lower_bound_best_s=0.95 * lb, lower_bound_search_s=0.95 * lb, picks=cubes,
                       retries=0,
                       detection_error_mm=tuple(2.0 * unit("det", i, *_key(trial)) for i in range(cubes)),
                       sim_time_s=task + 0.5, fates=("sorted",) * cubes, wall_time_s=0.01, planning_ms=(1.0,) * (2 * cubes))


def _key(trial: Trial) -> tuple[object, ...]:
    key: tuple[object, ...] = (trial.scenario, trial.seed, trial.lighting, trial.planner)
    return key if trial.robot == DEFAULT_ROBOT else (*key, trial.robot)


def rounded(value: float, digits: int) -> float | None:
    """Rounded for YAML; ``None`` for nan / inf."""
    return round(float(value), digits) if math.isfinite(value) else None
