"""Shared fixtures: a fixed terminal width for rich, the cell, and a CLI runner through the real entry point."""

from __future__ import annotations

import os

os.environ.setdefault("COLUMNS", "120")
os.environ.setdefault("NO_COLOR", "1")

from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402

import pytest  # noqa: E402

from wsort.cli import main  # noqa: E402
from wsort.config import Cell, load_cell  # noqa: E402


@pytest.fixture(scope="session")
def cell() -> Cell:
    return load_cell()


@dataclass
class CliResult:
    exit_code: int
    out: str
    err: str

    @property
    def output(self) -> str:
        return self.out + self.err


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., CliResult]:
    """Run ``wsort ARGS...`` through its console-script entry point and capture what it prints."""

    def run(*args: str) -> CliResult:
        capsys.readouterr()
        code = main([str(a) for a in args])
        cap = capsys.readouterr()
        return CliResult(code, cap.out, cap.err)

    return run
