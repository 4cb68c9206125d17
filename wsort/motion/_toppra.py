"""Import toppra without paying for matplotlib at start-up.

toppra imports ``matplotlib.pyplot`` at module level only for its plotting helpers, which wsort never
calls; the import costs ~0.7 s of every planning command's start-up. Until something uses matplotlib,
``matplotlib`` and ``matplotlib.pyplot`` are stand-ins that import the real modules on the first attribute
access (any attribute: ``matplotlib.use``, ``plt.figure``, a submodule import needing ``__path__``) and
from then on mirror them, so code that imports matplotlib later (``wsort bench --plots``) gets the real thing.

It also caches toppra's check of which solver packages are installed, which every parametrization repeats.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import types

_DEFERRED = ("matplotlib", "matplotlib.pyplot")


class _Deferred(types.ModuleType):
    """A module stand-in that becomes the real module when first used."""

    def __getattr__(self, attr: str) -> object:
        return getattr(_load_real(self.__name__), attr)


def _load_real(name: str) -> types.ModuleType:
    stubs = {n: sys.modules.pop(n) for n in _DEFERRED if isinstance(sys.modules.get(n), _Deferred)}
    for n, stub in stubs.items():
        stub.__dict__.update(importlib.import_module(n).__dict__)  # the stand-in mirrors the real module
    return sys.modules[name] if name in sys.modules else importlib.import_module(name)


def _defer() -> None:
    if any(n in sys.modules for n in _DEFERRED) or importlib.util.find_spec("matplotlib") is None:
        return
    parent, pyplot = _Deferred("matplotlib"), _Deferred("matplotlib.pyplot")
    for m in (parent, pyplot):
        m.__dict__["__spec__"] = None  # read by the import system; must not trigger the real import
    parent.__dict__["pyplot"] = pyplot
    sys.modules["matplotlib"], sys.modules["matplotlib.pyplot"] = parent, pyplot


_defer()

import functools  # noqa: E402

import toppra  # noqa: E402
import toppra.algorithm  # noqa: E402
import toppra.constraint  # noqa: E402
import toppra.solverwrapper  # noqa: E402
from toppra.interpolator import AbstractGeometricPath  # noqa: E402

# Every TOPPRA instance asks which solver packages are installed (``importlib.util.find_spec`` on each),
# ~0.7 ms per parametrization; the answer cannot change within a process.
toppra.solverwrapper.available_solvers = functools.cache(toppra.solverwrapper.available_solvers)

__all__ = ["AbstractGeometricPath", "toppra"]
