"""An output file written by a third party (a video encoder, a recording stream) and made visible atomically.

:func:`~wsort.config.io.atomic_write_bytes` writes bytes it holds; a video or a Rerun recording is streamed to
disk by a library while the run goes on. :class:`AtomicOutput` reserves a temporary file with a unique name in
the target's folder (two runs writing the same path never share one), hands its path to the writer, and on
:meth:`AtomicOutput.commit` flushes it to disk, gives it the mode the umask gives a new file and renames it
over the target. :meth:`AtomicOutput.abort` (an interrupted run, Ctrl-C) deletes it: an existing file at the
target is then left as it was, never replaced by a partial one. A symlink at the target is written through.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Sequence
from pathlib import Path

from wsort.errors import InputError


def _umask_mode() -> int:
    """The mode the umask gives a new regular file (0o666 & ~umask)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


class AtomicOutput:
    """A temporary file beside ``path`` that replaces it only when complete.

    Args:
        path: The target file.
        option: The option or key that named it (for error messages), e.g. ``"--video"``.
        suffixes: Accepted file suffixes (lower case, with the dot), or ``None`` for any.

    Raises:
        InputError: A suffix not in ``suffixes``, a missing folder, a target that is a folder or not a regular
            file (a device), or a folder that cannot be written.
    """

    def __init__(self, path: str | Path, option: str, suffixes: Sequence[str] | None = None) -> None:
        self.path = Path(path)
        self.option = option
        if suffixes is not None and self.path.suffix.lower() not in suffixes:
            raise InputError(f"{option}: expected a {' or '.join(suffixes)} path, got {self.path}")
        target = Path(os.path.realpath(self.path)) if self.path.is_symlink() else self.path
        folder = target.parent if str(target.parent) else Path(".")
        if not folder.is_dir():
            raise InputError(f"{option}: folder {folder} of {self.path} does not exist")
        if target.exists() and not stat.S_ISREG(target.stat().st_mode):
            kind = "a folder" if target.is_dir() else "not a regular file"
            raise InputError(f"{option}: {self.path} is {kind}; expected a file path")
        self.target = target
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}", dir=folder)
        except OSError as exc:
            raise InputError(f"{option}: cannot write to folder {folder} ({exc.strerror})") from None
        os.close(fd)
        self.tmp = Path(tmp)  # the writer writes here
        self.done = False

    def commit(self) -> Path:
        """Flush the temporary file to disk and rename it over the target; returns the path given."""
        if self.done:
            return self.path
        try:
            fd = os.open(self.tmp, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
            os.chmod(self.tmp, _umask_mode())
            os.replace(self.tmp, self.target)
        except OSError as exc:
            self.abort()
            raise InputError(f"{self.option}: cannot write {self.path} ({exc.strerror})") from None
        self.done = True
        with contextlib.suppress(OSError):  # the rename itself, on file systems that need it
            dfd = os.open(self.target.parent, os.O_RDONLY)
            try:
                os.fsync(dfd)
            finally:
                os.close(dfd)
        return self.path

    def abort(self) -> None:
        """Delete the temporary file; the target is left as it was."""
        self.done = True
        self.tmp.unlink(missing_ok=True)


__all__ = ["AtomicOutput"]
