"""Reading YAML safely and writing files atomically (a temporary file in the same folder, then a rename)."""

from __future__ import annotations

import math
import os
import stat
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from wsort.errors import ConfigError


def load_yaml(path: str | Path) -> Any:
    """Read a YAML file safely.

    Raises:
        ConfigError: The file is missing, unreadable or not valid YAML.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(p, None, "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(p, None, f"cannot read ({exc.__class__.__name__}: {exc})") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "syntax error"
        raise ConfigError(p, None, f"not valid YAML{where}: {problem}") from None


def _umask() -> int:
    """The process's umask (read by setting and restoring it; there is no read-only call)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def resolve_output(path: str | Path) -> Path:
    """The file an output to ``path`` really replaces: symlinks are followed (written through).

    Raises:
        InputError: ``path`` is a folder, a device or another non-regular file, or its folder is missing.
    """
    from wsort.errors import InputError

    p = Path(path)
    target = Path(os.path.realpath(p)) if p.is_symlink() else p
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"{p}: cannot write ({exc.strerror})") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise InputError(f"{p}: is a folder, expected a file path")
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise InputError(f"{p}: is a device or special file, not a regular file; refusing to replace it")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{p}: output folder {folder} does not exist")
    return target


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a uniquely named temporary file in its folder and a rename.

    A symlink is written through (its target is replaced, the link kept); a folder, a device or another
    special file is never replaced. The new file keeps an existing file's permission bits, else gets the mode
    the umask gives (0666 & ~umask), as ``open()`` would. The file is fsynced before the rename and the folder
    after it, so a crash leaves either the old or the new contents.

    Raises:
        InputError: The path is a folder or a special file, or the folder does not exist or cannot be written.
    """
    from wsort.errors import InputError

    p = Path(path)
    target = resolve_output(p)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        mode = stat.S_IMODE(os.stat(target).st_mode)
    except OSError:
        mode = 0o666 & ~_umask()
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise InputError(f"{p}: cannot write to folder {folder} ({exc.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fchmod(fh.fileno(), mode)
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(f"{p}: cannot write ({exc.strerror})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_folder(folder)
    return p


def _fsync_folder(folder: Path) -> None:
    """Flush a folder's entry list to disk (the rename); a file system that cannot is left as it is."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` as UTF-8 atomically (:func:`atomic_write_bytes`); a file name that is not UTF-8 quoted in
    it is written with ``\\udcNN`` escapes rather than failing."""
    return atomic_write_bytes(path, text.encode("utf-8", "backslashreplace"))


def to_plain(value: Any) -> Any:
    """Convert numpy scalars/arrays, tuples and dataclasses into plain YAML-safe Python values."""
    import dataclasses

    import numpy as np

    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist())
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value


def dump_yaml(data: Any) -> str:
    return yaml.safe_dump(to_plain(data), sort_keys=False, default_flow_style=None, width=110)


def write_yaml(path: str | Path, data: Any, header: str = "") -> Path:
    """Write ``data`` as YAML atomically; ``header`` lines are written as comments on top."""
    head = "".join(f"# {line}\n" for line in header.splitlines()) if header else ""
    return atomic_write_text(path, head + dump_yaml(data))


def parse_float_list(text: str, option: str, n: int | None = None) -> list[float]:
    """Parse ``"a,b,c"`` from a command-line option, naming the option on error."""
    from wsort.errors import InputError

    try:
        vals = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise InputError(f"{option}: expected comma-separated numbers, got {text!r}") from None
    if not all(math.isfinite(v) for v in vals):
        raise InputError(f"{option}: expected finite numbers, got {text!r}")
    if n is not None and len(vals) != n:
        raise InputError(f"{option}: expected {n} comma-separated numbers, got {text!r}")
    return vals
