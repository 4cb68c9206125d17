"""Import toppra without paying for matplotlib at start-up.

toppra imports ``matplotlib.pyplot`` at module level only for its plotting helpers, which wsort never
calls; the import costs ~0.7 s of every planning command's start-up. Until something uses matplotlib,
``matplotlib`` and ``matplotlib.pyplot`` are stand-ins that import the real modules on the first attribute
access (any attribute: ``matplotlib.use``, ``plt.figure``, a submodule import needing ``__path__``) and
from then on mirror them, so code that imports matplotlib later (``wsort bench --plots``) gets the real thing.

It also caches toppra's check of which solver packages are installed, which every parametrization repeats,
and provides :class:`LeanTOPPRA`, the same algorithm with its passes as tight loops.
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
import math  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
import toppra  # noqa: E402
import toppra.algorithm  # noqa: E402
import toppra.constraint  # noqa: E402
import toppra.solverwrapper  # noqa: E402
from toppra.constants import SMALL, TINY  # noqa: E402
from toppra.interpolator import AbstractGeometricPath  # noqa: E402

# Every TOPPRA instance asks which solver packages are installed (``importlib.util.find_spec`` on each),
# ~0.7 ms per parametrization; the answer cannot change within a process.
toppra.solverwrapper.available_solvers = functools.cache(toppra.solverwrapper.available_solvers)



class LeanTOPPRA(toppra.algorithm.TOPPRA):
    """toppra's TOPPRA with its two passes written as tight loops.

    ``compute_parameterization`` makes exactly the solver calls of
    ``ReachabilityAlgorithm.compute_parameterization`` (backward pass: the controllable sets; forward
    pass: the greedy fastest controllable speeds), with the same arguments in the same order and the same
    arithmetic between them, so it returns the same numbers; it only drops the per-step allocations,
    NaN scans of small arrays and logging checks, which cost as much as the solves on short problems.
    Anything unusual (a NaN from a solver, an uncontrollable start) is handed to toppra's own method,
    which then handles it as it always does.
    """

    def compute_parameterization(self, sd_start: float, sd_end: float, return_data: bool = False) -> Any:
        sw = self.solver_wrapper
        n_vars = sw.get_no_vars()
        if return_data or sd_start < 0 or sd_end < 0 or n_vars != 2:  # (2: no auxiliary variables)
            return super().compute_parameterization(sd_start, sd_end, return_data)
        solve = sw.solve_stagewise_optim
        n = self._N
        # backward pass (compute_controllable_sets and _one_step)
        K = np.zeros((n + 1, 2))
        lo = hi = sd_end**2
        K[n] = [lo, hi]
        g_upper = np.zeros(n_vars)
        g_upper[0] = 1e-9
        g_upper[1] = -1
        g_lower = -g_upper
        sw.setup_solver()
        for i in range(n - 1, -1, -1):
            x_upper = solve(i, None, g_upper, math.nan, math.nan, lo, hi)[1]
            x_lower = solve(i, None, g_lower, math.nan, math.nan, lo, hi)[1]
            if math.isnan(x_lower) or math.isnan(x_upper):
                sw.close_solver()
                return super().compute_parameterization(sd_start, sd_end)
            lo, hi = (0.0 if x_lower < 0 else x_lower), x_upper  # as compute_controllable_sets clamps
            K[i, 0], K[i, 1] = lo, hi
        sw.close_solver()
        x_start = sd_start**2
        if x_start + SMALL < K[0, 0] or K[0, 1] + SMALL < x_start:
            return super().compute_parameterization(sd_start, sd_end)
        # forward pass (_forward_step and the clamping of compute_parameterization)
        deltas = sw.get_deltas()
        xs = np.zeros(n + 1)
        us = np.zeros(n)
        xs[0] = x_start
        g = np.zeros(n_vars)
        g[1] = -1
        sw.setup_solver()
        x = xs[0]
        for i in range(n):
            g[0] = -2 * deltas[i]
            u = solve(i, None, g, x, x, K[i + 1, 0], K[i + 1, 1])[0]
            if math.isnan(u):
                sw.close_solver()
                return super().compute_parameterization(sd_start, sd_end)
            us[i] = u
            x_next = xs[i] + 2 * deltas[i] * us[i]
            x_next = max(x_next - TINY, 0.9999 * x_next)
            xs[i + 1] = min(K[i + 1, 1], max(K[i + 1, 0], x_next))
            x = xs[i + 1]
        sw.close_solver()
        data = self._problem_data
        data.K = K
        data.sd_vec = np.sqrt(xs)
        data.sdd_vec = np.copy(us)
        data.return_code = (toppra.algorithm.ParameterizationReturnCode.ErrUnknown if np.isnan(data.sd_vec).any()
                            else toppra.algorithm.ParameterizationReturnCode.Ok)
        return data.sdd_vec, data.sd_vec, np.zeros((n, 0))


__all__ = ["AbstractGeometricPath", "LeanTOPPRA", "toppra"]
