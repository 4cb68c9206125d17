"""Issue 16: bad input refused with one line and exit 2, outputs that never lose or overwrite anything."""

from __future__ import annotations

import os
import shutil
import stat
from pathlib import Path

import pytest

from wsort.config import atomic_write_text
from wsort.errors import InputError


def one_line_exit_2(r, *needles: str) -> None:
    assert r.exit_code == 2, r.output
    assert r.err.strip().count("\n") == 0 and "Traceback" not in r.output, r.err
    for n in needles:
        assert n in r.err, (n, r.err)


@pytest.fixture(scope="module")
def capture_png(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A neutral ABC capture with its sidecar, as `wsort capture` writes it."""
    from wsort.config import load_cell
    from wsort.sim.capture import capture_sim

    png = tmp_path_factory.mktemp("rel") / "abc.png"
    capture_sim(load_cell()).save(png)
    return png


def _copy_capture(src: Path, folder: Path, name: str = "in.png") -> Path:
    dst = folder / name
    shutil.copy(src, dst)
    shutil.copy(src.with_suffix(".yaml"), dst.with_suffix(".yaml"))
    return dst


# ---------------------------------------------------------------------------------------------- atomic writes
def test_atomic_write_refuses_folders_and_special_files(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(InputError, match="special file"):
        atomic_write_text(fifo, "x")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)  # still a FIFO, not replaced by a regular file
    with pytest.raises(InputError, match="is a folder"):
        atomic_write_text(tmp_path, "x")


def test_atomic_write_goes_through_symlinks(tmp_path: Path) -> None:
    real = tmp_path / "real.yaml"
    real.write_text("old")
    link = tmp_path / "link.yaml"
    link.symlink_to(real)
    atomic_write_text(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_atomic_write_keeps_modes_and_fsyncs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    synced: list[int] = []
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real_fsync(fd)))
    old = os.umask(0o022)
    try:
        atomic_write_text(tmp_path / "new.yaml", "x")
        existing = tmp_path / "shared.yaml"
        existing.write_text("old")
        existing.chmod(0o640)
        atomic_write_text(existing, "y")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "new.yaml").st_mode) == 0o644  # what the umask gives, not 0600
    assert stat.S_IMODE(os.stat(existing).st_mode) == 0o640 and existing.read_text() == "y"
    assert len(synced) == 4  # the file and its folder, twice
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temp file left
