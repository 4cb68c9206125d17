"""Checking a run's output paths before any work starts: writable, distinct, and never one of its inputs.

A command lists what it will write (``{"--out": path, "--log": path}``) and what it reads
(``{"--vision": path, "IMAGE": path}``); :func:`check_outputs` refuses, with one line naming the options,
an output that is a folder or a device, whose folder is missing or not writable, that two outputs share, or
that is an input of the same run (symlinks and hard links included).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

from wsort.config.io import resolve_output
from wsort.errors import InputError

SIDECAR_HEADER = "# wsort capture sidecar"  # the first line of every capture sidecar (wsort.camera.Frame.save)


def _identity(path: Path) -> tuple[object, ...]:
    """What makes two paths the same file: (device, inode) when it exists, else its resolved path."""
    try:
        st = os.stat(path)
        return ("inode", st.st_dev, st.st_ino)
    except OSError:
        return ("path", os.path.realpath(path))


def _probe_folder(label: str, path: Path, target: Path) -> None:
    """Create and remove a temporary file beside ``target``: the folder really takes new files."""
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".probe", dir=folder)
    except OSError as exc:
        raise InputError(f"{label}: {path}: cannot write to folder {folder} ({exc.strerror})") from None
    os.close(fd)
    Path(tmp).unlink(missing_ok=True)


def check_outputs(outputs: Mapping[str, str | Path | None], inputs: Mapping[str, str | Path | None] | None = None) -> None:
    """Refuse a run whose outputs cannot be written, collide with each other, or would overwrite an input.

    Args:
        outputs: Option name (e.g. ``"--out"``) -> the file it will write (``None``: not written).
        inputs: Option or argument name -> a file the run reads (``None``: none).

    Raises:
        InputError: One line naming the option(s) at fault.
    """
    seen: dict[tuple[object, ...], str] = {}
    ins = {k: Path(v) for k, v in (inputs or {}).items() if v is not None}
    in_ids = {_identity(p): k for k, p in ins.items() if p.exists()}
    for label, value in outputs.items():
        if value is None:
            continue
        path = Path(value)
        try:
            target = resolve_output(path)
        except InputError as exc:
            raise InputError(f"{label}: {exc}") from None
        ident = _identity(target)
        if ident in seen:
            raise InputError(f"{label}: {path} is also {seen[ident]}; give each output its own file")
        if ident in in_ids:
            raise InputError(f"{label}: {path} is the input {in_ids[ident]} of this run; refusing to overwrite it")
        seen[ident] = label
        _probe_folder(label, path, target)


def check_sidecar_target(label: str, sidecar: Path) -> None:
    """Refuse to replace an existing YAML file beside a capture that is not a capture sidecar (e.g.
    ``--out calib/vision.png`` would replace calib/vision.yaml)."""
    if not sidecar.exists():
        return
    try:
        with sidecar.open("rb") as fh:
            first = fh.readline(200).decode("utf-8", "replace")
    except OSError as exc:
        raise InputError(f"{label}: cannot read {sidecar} ({exc.strerror})") from None
    if not first.startswith(SIDECAR_HEADER):
        raise InputError(f"{label}: the capture's sidecar {sidecar} would replace an existing file that is not a "
                         "capture sidecar; choose another --out")


def sidecar_of(image: str | Path) -> Path:
    """The sidecar YAML beside an image (same stem)."""
    return Path(image).with_suffix(".yaml")


__all__ = ["SIDECAR_HEADER", "check_outputs", "check_sidecar_target", "sidecar_of"]
