"""The bench's PNG plots (matplotlib, Agg backend, imported only when plotting).

- ``task_time.png``: task time per scenario, one box per planner (log scale: the MoveIt-defaults baseline is
  about ten times slower);
- ``ratio.png``: distribution of task time / lower bound per planner;
- ``joint_velocity.png``: one trial's joint speeds |qd| against the velocity limits, from its joint log.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from wsort.bench.report import PLANNER_TITLES
from wsort.bench.spec import PLANNERS, Trial
from wsort.bench.trial import TrialResult

COLORS = {"wsort": "#1f77b4", "stop-and-go": "#ff7f0e", "moveit-defaults": "#7f7f7f"}
DPI = 110


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_task_time(results: Sequence[TrialResult], path: Path) -> Path:
    """Box plot of the successful trials' task time [s] per scenario and planner."""
    plt = _pyplot()
    scenarios = list(dict.fromkeys(r.trial.scenario for r in results))
    planners = [p for p in PLANNERS if any(r.trial.planner == p for r in results)]
    width = 0.8 / max(1, len(planners))
    fig, ax = plt.subplots(figsize=(2.4 + 1.6 * len(scenarios), 4.6))
    for j, planner in enumerate(planners):
        data, pos = [], []
        for i, scenario in enumerate(scenarios):
            vals = [r.task_time_s for r in results if r.trial.scenario == scenario and r.trial.planner == planner
                    and not r.failed]
            if vals:
                data.append(vals)
                pos.append(i + (j - (len(planners) - 1) / 2) * width)
        if data:
            color = COLORS.get(planner, "#2ca02c")
            bp = ax.boxplot(data, positions=pos, widths=width * 0.85, patch_artist=True, manage_ticks=False,
                            showfliers=False, medianprops={"color": "k"})
            for box in bp["boxes"]:
                box.set_facecolor(color)
                box.set_alpha(0.5)
            for x, vals in zip(pos, data, strict=True):  # every trial as a dot, so a box of one is visible too
                ax.plot([x] * len(vals), vals, ".", color=color, markersize=4)
            ax.plot([], [], "s", color=color, label=PLANNER_TITLES.get(planner, planner))
    ax.set_xticks(range(len(scenarios)), scenarios)
    ax.set_yscale("log")
    from matplotlib.ticker import ScalarFormatter

    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(ScalarFormatter())
    ax.set_ylabel("task time [s] (simulated, log scale)")
    ax.set_title("Task time per scenario (successful trials)")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=len(planners) or 1, fontsize="small",
              frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_ratio(results: Sequence[TrialResult], path: Path) -> Path:
    """Histogram of task time / lower bound per planner (successful trials), log-spaced bins."""
    plt = _pyplot()
    import numpy as np

    ratios = {p: [r.ratio for r in results if r.trial.planner == p and not r.failed and math.isfinite(r.ratio)]
              for p in PLANNERS}
    every = [v for vals in ratios.values() for v in vals]
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    if every:
        lo, hi = max(min(min(every), 1.0) * 0.95, 1e-3), max(every) * 1.05
        bins = np.geomspace(lo, hi, 40)
        for planner, vals in ratios.items():
            if vals:
                ax.hist(vals, bins=bins, alpha=0.7, color=COLORS[planner],
                        label=f"{PLANNER_TITLES[planner]} (n={len(vals)}, median {np.median(vals):.2f})")
        ax.axvline(1.0, color="k", linestyle="--", linewidth=1, label="lower bound")
        ax.set_xscale("log")
        ax.legend(fontsize="small")
    ax.set_xlabel("task time / lower bound")
    ax.set_ylabel("trials")
    ax.set_title("Time ratio to the lower bound")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_joint_velocity(log_csv: Path, velocity_limits: Sequence[float], path: Path, title: str = "") -> Path:
    """|qd| of every arm joint against its velocity limit, from a joint log CSV.

    The log has the header ``t,<joint names>,gripper`` and one row per simulation step, positions in rad; the
    speeds are central differences of the positions, qd[k] = (q[k+1] - q[k-1]) / (t[k+1] - t[k-1]) [rad/s].

    Args:
        log_csv: The joint log.
        velocity_limits: Per arm joint [rad/s].
        path: The PNG to write.
        title: Plot title.
    """
    plt = _pyplot()
    import numpy as np

    with open(log_csv, encoding="utf-8") as fh:
        names = fh.readline().strip().split(",")[1:-1]
    data = np.loadtxt(log_csv, delimiter=",", skiprows=1, ndmin=2)
    t, q = data[:, 0], data[:, 1:1 + len(names)]  # [s], [rad]
    qd = np.abs(np.gradient(q, t, axis=0)) if len(t) > 2 else np.zeros_like(q)  # [rad/s]
    n = len(names)
    fig, axes = plt.subplots(n, 1, figsize=(8.0, 1.3 * n + 0.8), sharex=True, squeeze=False)
    for i, (ax, name) in enumerate(zip(axes[:, 0], names, strict=True)):
        ax.plot(t - t[0], qd[:, i], color="#1f77b4", linewidth=0.8)
        if i < len(velocity_limits):
            ax.axhline(velocity_limits[i], color="#d62728", linestyle="--", linewidth=1)
            ax.set_ylim(0, 1.15 * max(velocity_limits[i], float(qd[:, i].max())))
        ax.set_ylabel(f"{name}\n[rad/s]", fontsize="small")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s] (simulated)")
    axes[0, 0].set_title(title or "Joint speed |qd| against the velocity limit (dashed)")
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def write_plots(results: Sequence[TrialResult], folder: Path, *, joint_log: Path | None = None,
                joint_log_trial: Trial | None = None, velocity_limits: Sequence[float] = ()) -> list[Path]:
    """Write every plot into ``folder`` (it must exist); the joint-velocity plot only if the log exists.

    Returns:
        The PNG files written.
    """
    out = [plot_task_time(results, folder / "task_time.png"), plot_ratio(results, folder / "ratio.png")]
    if joint_log is not None and joint_log.is_file():
        title = f"{joint_log_trial.label}: |qd| against the velocity limit (dashed)" if joint_log_trial else ""
        out.append(plot_joint_velocity(joint_log, velocity_limits, folder / "joint_velocity.png", title))
    return out
