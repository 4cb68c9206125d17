"""Locating the data shipped with wsort (``data/``, robots included, and ``calib/``), in a checkout or an installed wheel."""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent


@cache
def project_root() -> Path:
    """The folder that holds ``data/`` and ``calib/``.

    ``$WSORT_ROOT`` wins; then a wheel's bundled copy (``wsort/_shipped``); then the source checkout.
    """
    env = os.environ.get("WSORT_ROOT")
    if env:
        return Path(env)
    shipped = _PACKAGE_DIR / "_shipped"
    if (shipped / "data").is_dir():
        return shipped
    return _PACKAGE_DIR.parent


def data_path(*parts: str) -> Path:
    """Path of a file under ``data/``."""
    return project_root().joinpath("data", *parts)


def resolve(path: str | Path) -> Path:
    """Resolve a path named inside a data file against the project root."""
    p = Path(path)
    return p if p.is_absolute() else project_root() / p


def calib_path(name: str) -> Path:
    """Default location of a calibration file: ``./calib/<name>`` if present, else the shipped default."""
    local = Path("calib") / name
    if local.exists():
        return local
    shipped = project_root() / "calib" / name
    return shipped if shipped.exists() else local
