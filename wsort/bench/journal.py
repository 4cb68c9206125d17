"""The bench's journal: every finished trial appended as it ends, so an interrupted bench loses nothing finished.

The journal is a JSON-lines file beside bench.yaml (``bench.yaml.journal``): a header line naming the bench it
belongs to (its options and the SHA-256 of its input files), then one line per finished trial with every field
of its :class:`~wsort.bench.trial.TrialResult`, floats written exactly (``repr``), so a result read back is
the same result. ``wsort bench --resume`` reads it, runs only the trials it lacks, and gives the bench.yaml
an uninterrupted run would have given, apart from ``wall`` keys. A line cut short by a kill is dropped on
reading. The bench removes its journal once bench.yaml is written.

Each line is flushed to the operating system as it is written (it survives the bench's process being
killed); ``fsync`` runs at most every :data:`FSYNC_S` (and at the end), which bounds what a power loss takes.
"""

from __future__ import annotations

import dataclasses
import json
import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import IO, Any

from wsort.bench.spec import Trial
from wsort.bench.trial import TrialResult
from wsort.errors import ConfigError, InputError

JOURNAL_VERSION = 1
HEADER_KEY = "wsort_bench_journal"  # the header line's key; its value is the version
FSYNC_S = 1.0  # [s] at most this long between two fsyncs of the journal


def result_record(result: TrialResult) -> dict[str, Any]:
    """One journal line's data: every field of ``result``, the trial as a mapping."""
    rec: dict[str, Any] = {}
    for f in dataclasses.fields(result):
        value = getattr(result, f.name)
        rec[f.name] = dataclasses.asdict(value) if f.name == "trial" else list(value) if isinstance(value, tuple) else value
    return rec


def result_from_record(rec: Mapping[str, Any]) -> TrialResult:
    """The inverse of :func:`result_record`.

    Raises:
        KeyError, TypeError, ValueError: ``rec`` is not a record.
    """
    names = {f.name for f in dataclasses.fields(TrialResult)}
    unknown = set(rec) - names
    if unknown:
        raise ValueError(f"unknown fields {sorted(unknown)}")
    kw: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in rec.items() if k != "trial"}
    trial: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in rec["trial"].items()}
    return TrialResult(trial=Trial(**trial), **kw)


class Journal:
    """An open journal, appended to as results arrive. Use :meth:`open`."""

    def __init__(self, path: Path, fh: IO[bytes]) -> None:
        self.path = path
        self._fh: IO[bytes] | None = fh
        self._synced = time.monotonic()

    @classmethod
    def open(cls, path: Path, fingerprint: Mapping[str, Any], *, resume: bool) -> tuple[Journal, dict[Trial, TrialResult]]:
        """Start a journal at ``path``, or with ``resume`` continue the one there.

        Args:
            fingerprint: What identifies the bench (options, input digests); plain JSON data.
            resume: Continue a journal left by an interrupted bench (none there: start one).

        Returns:
            The journal, and the results it already holds (empty for a new one).

        Raises:
            InputError: A journal is there without ``resume`` (it holds an interrupted bench's work), or it is of
                another bench; ConfigError: it is not a journal.
        """
        plain = json.loads(json.dumps(fingerprint))
        if path.exists() and not resume:
            raise InputError(f"{path}: an interrupted bench's journal is there; pass --resume to continue it, "
                             "or delete it to start again")
        if resume and path.exists():
            finished, good_bytes = _read(path, plain)
            fh: IO[bytes] = open(path, "r+b")  # noqa: SIM115 - kept open while the bench runs, closed by close()
            fh.truncate(good_bytes)  # drop a last line cut short by a kill
            fh.seek(good_bytes)
            return cls(path, fh), finished
        folder = path.parent if str(path.parent) else Path(".")
        if not folder.is_dir():
            raise InputError(f"{path}: journal folder {folder} does not exist")
        try:
            fh = open(path, "wb")  # noqa: SIM115
        except OSError as exc:
            raise InputError(f"{path}: cannot write the journal ({exc.strerror})") from None
        journal = cls(path, fh)
        journal._write({HEADER_KEY: JOURNAL_VERSION, "fingerprint": plain})
        journal.sync()
        return journal, {}

    def append(self, result: TrialResult) -> None:
        """Append one finished trial (flushed now; fsynced at most every :data:`FSYNC_S`)."""
        self._write(result_record(result))
        if time.monotonic() - self._synced > FSYNC_S:
            self.sync()

    def sync(self) -> None:
        if self._fh is not None:
            self._fh.flush()
            os.fsync(self._fh.fileno())
            self._synced = time.monotonic()

    def close(self) -> None:
        if self._fh is not None:
            self.sync()
            self._fh.close()
            self._fh = None

    def remove(self) -> None:
        """Close and delete the journal (its bench's outputs are written)."""
        self.close()
        self.path.unlink(missing_ok=True)

    def _write(self, data: Mapping[str, Any]) -> None:
        assert self._fh is not None, "the journal is closed"
        self._fh.write(json.dumps(data, separators=(",", ":")).encode("utf-8") + b"\n")
        self._fh.flush()


def _read(path: Path, fingerprint: Mapping[str, Any]) -> tuple[dict[Trial, TrialResult], int]:
    """The results in the journal at ``path`` and the length of its complete lines [bytes]."""
    data = path.read_bytes()
    lines = data.split(b"\n")
    complete = lines[:-1]  # the text after the last newline, if any, is a line cut short
    if not complete:
        raise ConfigError(path, None, "not a wsort bench journal (no header line)")
    try:
        header = json.loads(complete[0])
    except ValueError:
        header = None
    if not isinstance(header, dict) or header.get(HEADER_KEY) != JOURNAL_VERSION:
        raise ConfigError(path, None, f"not a wsort bench journal of version {JOURNAL_VERSION}")
    theirs = header.get("fingerprint", {})
    if theirs != fingerprint:
        keys = sorted(k for k in set(theirs) | set(fingerprint) if theirs.get(k) != fingerprint.get(k))
        raise InputError(f"{path}: the journal is of another bench (it differs in: {', '.join(keys)}); "
                         "run the same command as the interrupted bench, or delete the journal")
    finished: dict[Trial, TrialResult] = {}
    good = len(complete[0]) + 1
    for number, line in enumerate(complete[1:], start=2):
        try:
            res = result_from_record(json.loads(line))
        except (ValueError, KeyError, TypeError) as exc:
            if number == len(complete):  # a last line cut short by a kill, ending in a stray newline
                break
            raise ConfigError(path, f"line {number}", f"not a trial record ({type(exc).__name__}: {exc})") from None
        finished[res.trial] = res
        good += len(line) + 1
    return finished, good
