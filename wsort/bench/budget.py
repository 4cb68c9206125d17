"""How long a trial is expected to take, its default timeout, and how many trials go to a worker at once.

The expected times are wall-clock seconds of one trial on one core of the 2-core development host (the
standard bench: ~3-7 s for wsort and stop-and-go, ~10x that for MoveIt defaults' scaled-down limits). They only
size things: the default per-trial timeout is :data:`TIMEOUT_FACTOR` times them (generous: a slow machine or
a busy host must not time a sound trial out) and never below :data:`MIN_TIMEOUT_S`.
"""

from __future__ import annotations

import math

from wsort.bench.spec import Trial

EXPECTED_TRIAL_S = {"wsort": 6.0, "stop-and-go": 8.0, "moveit-defaults": 60.0}  # [s] wall, 3 cubes, one core
EXPECTED_DRY_RUN_S = 0.001  # [s] a synthetic trial (a few hashes)
REFERENCE_CUBES = 3  # the cube count of the expected times; more cubes take proportionally longer
TIMEOUT_FACTOR = 20.0  # default timeout / expected time
MIN_TIMEOUT_S = 60.0  # [s] no default timeout is shorter (start-up of a cold worker, a loaded host)
TARGET_BATCH_S = 15.0  # [s] expected work per batch: a worker's death or an interrupt loses at most this much
BATCHES_PER_WORKER = 4  # at least this many batches per worker, so the last ones balance the load
MAX_BATCH = 100  # trials per batch at most (dry runs: a few ms of work)


def expected_trial_s(trial: Trial, *, cubes: int | None = None, dry_run: bool = False) -> float:
    """The expected wall time of ``trial`` [s] on one core."""
    if dry_run:
        return EXPECTED_DRY_RUN_S
    scale = max(1.0, (cubes or REFERENCE_CUBES) / REFERENCE_CUBES) if trial.scenario == "random" else 1.0
    return EXPECTED_TRIAL_S.get(trial.planner, max(EXPECTED_TRIAL_S.values())) * scale


def default_timeout_s(trial: Trial, *, cubes: int | None = None, dry_run: bool = False) -> float:
    """The default per-trial timeout [s]: :data:`TIMEOUT_FACTOR` x the expected time, at least :data:`MIN_TIMEOUT_S`."""
    return max(MIN_TIMEOUT_S, TIMEOUT_FACTOR * expected_trial_s(trial, cubes=cubes, dry_run=dry_run))


def batch_size(n_trials: int, workers: int, expected_s: float) -> int:
    """Trials per batch: about :data:`TARGET_BATCH_S` of work, at least :data:`BATCHES_PER_WORKER` batches per worker.

    Args:
        n_trials: Trials to run.
        workers: Workers (processes) running them.
        expected_s: Expected time of one trial [s].
    """
    by_time = math.floor(TARGET_BATCH_S / max(expected_s, 1e-9))
    by_balance = math.ceil(n_trials / (BATCHES_PER_WORKER * max(1, workers)))
    return max(1, min(MAX_BATCH, by_time, by_balance))
