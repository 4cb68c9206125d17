"""The competition as a library: trials, a parallel runner, aggregates, the report and plots (``wsort bench``)."""

from wsort.bench.aggregate import ALL_SCENARIOS, Aggregate, Stats, aggregate, percentile
from wsort.bench.faults import FAULT_ENV, InjectedFault, parse_faults
from wsort.bench.report import bench_document, headline, markdown_report, strip_wall
from wsort.bench.runner import default_jobs, run_trials
from wsort.bench.spec import PLANNERS, BenchSpec, Trial, format_seeds, make_spec, parse_names, parse_seeds
from wsort.bench.trial import JointLogRequest, TrialFn, TrialResult, TrialSettings, run_trial, synthetic_trial

__all__ = [
    "ALL_SCENARIOS",
    "FAULT_ENV",
    "PLANNERS",
    "Aggregate",
    "BenchSpec",
    "InjectedFault",
    "JointLogRequest",
    "Stats",
    "Trial",
    "TrialFn",
    "TrialResult",
    "TrialSettings",
    "aggregate",
    "bench_document",
    "default_jobs",
    "format_seeds",
    "headline",
    "make_spec",
    "markdown_report",
    "parse_faults",
    "parse_names",
    "parse_seeds",
    "percentile",
    "run_trial",
    "run_trials",
    "strip_wall",
    "synthetic_trial",
]
