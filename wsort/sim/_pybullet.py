"""Import pybullet without its build-time banner on stdout (it would corrupt ``--json`` output)."""

from __future__ import annotations

import contextlib
import os
import sys


def _import_quietly():  # type: ignore[no-untyped-def]
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # stdout replaced (tests, notebooks): nothing to hide
        import pybullet

        return pybullet
    sys.stdout.flush()
    saved = os.dup(fd)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
        import pybullet
    finally:
        with contextlib.suppress(OSError):
            os.dup2(saved, fd)
        os.close(saved)
        os.close(devnull)
    return pybullet


p = _import_quietly()
