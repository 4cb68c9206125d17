"""Import pybullet without its build-time banner (printed from C on import)."""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from types import ModuleType


def _import_quietly() -> ModuleType:
    fds = []
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
            fds.append(stream.fileno())
        except (AttributeError, OSError, ValueError):  # stream replaced (tests, notebooks)
            pass
    saved = [os.dup(fd) for fd in fds]
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in fds:
            os.dup2(devnull, fd)
        import pybullet

        with contextlib.suppress(Exception):  # the banner may sit in C's stdio buffer
            ctypes.CDLL(None).fflush(None)
    finally:
        for fd, s in zip(fds, saved, strict=True):
            with contextlib.suppress(OSError):
                os.dup2(s, fd)
            os.close(s)
        os.close(devnull)
    return pybullet


p = _import_quietly()
