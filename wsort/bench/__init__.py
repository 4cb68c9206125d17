"""The competition as a library: trials, executors (local pool, Dask), the journal, aggregates, the report and plots."""

from wsort.bench.aggregate import ALL_SCENARIOS, Aggregate, Stats, aggregate, percentile
from wsort.bench.attempt import WORKER_DIED, Job, execute, run_batch, timeout_error
from wsort.bench.budget import batch_size, default_timeout_s, expected_trial_s
from wsort.bench.executor import ExecutorError, TrialExecutor
from wsort.bench.faults import FAULT_ENV, InjectedFault, parse_faults
from wsort.bench.guard import TrialTimeout, call_with_timeout
from wsort.bench.inputs import InputFile
from wsort.bench.interrupt import BenchInterrupted, interrupts_raise, raise_if_interrupted
from wsort.bench.journal import Journal
from wsort.bench.local_pool import LocalPoolExecutor, default_jobs
from wsort.bench.report import bench_document, headline, markdown_report, strip_wall
from wsort.bench.runner import run_trials
from wsort.bench.spec import (
    DEFAULT_ROBOT,
    PLANNERS,
    BenchSpec,
    Trial,
    format_seeds,
    make_spec,
    parse_names,
    parse_seeds,
)
from wsort.bench.trial import TrialFn, TrialResult, TrialSettings, run_trial, synthetic_trial

__all__ = [
    "ALL_SCENARIOS",
    "DEFAULT_ROBOT",
    "FAULT_ENV",
    "PLANNERS",
    "WORKER_DIED",
    "Aggregate",
    "BenchInterrupted",
    "BenchSpec",
    "ExecutorError",
    "InjectedFault",
    "InputFile",
    "Job",
    "Journal",
    "LocalPoolExecutor",
    "Stats",
    "Trial",
    "TrialExecutor",
    "TrialFn",
    "TrialResult",
    "TrialSettings",
    "TrialTimeout",
    "aggregate",
    "batch_size",
    "bench_document",
    "call_with_timeout",
    "default_jobs",
    "default_timeout_s",
    "execute",
    "expected_trial_s",
    "format_seeds",
    "headline",
    "interrupts_raise",
    "raise_if_interrupted",
    "make_spec",
    "markdown_report",
    "parse_faults",
    "parse_names",
    "parse_seeds",
    "percentile",
    "run_batch",
    "run_trial",
    "run_trials",
    "strip_wall",
    "synthetic_trial",
    "timeout_error",
]
