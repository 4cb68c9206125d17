"""bench --rerun DIR: one Rerun recording per trial; --rerun-failed keeps only the failed trials' ones."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("rerun", reason="rerun-sdk (wsort[viz]) is not installed")


def test_bench_records_each_trial_and_keeps_only_the_failed_ones_when_asked(run_cli, tmp_path: Path) -> None:
    every, failed = tmp_path / "every", tmp_path / "failed"
    common = ("bench", "--scenarios", "ABC", "--seeds", "0", "--planners", "wsort", "--jobs", "1")
    r = run_cli(*common, "--rerun", every, "--out", tmp_path / "a.yaml", "--report", tmp_path / "a.md")
    assert r.exit_code == 0, r.output
    assert [p.name for p in every.iterdir()] == ["ABC-s0-neutral-wsort.rrd"]
    assert (every / "ABC-s0-neutral-wsort.rrd").stat().st_size > 10_000
    r = run_cli(*common, "--rerun", failed, "--rerun-failed", "--out", tmp_path / "b.yaml", "--report", tmp_path / "b.md")
    assert r.exit_code == 0, r.output
    assert failed.is_dir() and not any(failed.iterdir())  # the trial sorted every cube: nothing kept


def test_rerun_failed_needs_a_folder(run_cli, tmp_path: Path) -> None:
    r = run_cli("bench", "--dry-run", "--seeds", "0", "--rerun-failed", "--out", tmp_path / "a.yaml")
    assert r.exit_code == 2 and "--rerun-failed: needs --rerun DIR" in r.err
