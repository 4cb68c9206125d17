"""Import toppra without paying for matplotlib at start-up.

toppra imports ``matplotlib.pyplot`` at module level only for its plotting helpers, which wsort never
calls; the import costs ~0.7 s of every planning command's start-up. Until something uses matplotlib,
``matplotlib`` and ``matplotlib.pyplot`` are stand-ins that import the real modules on the first attribute
access (any attribute: ``matplotlib.use``, ``plt.figure``, a submodule import needing ``__path__``) and
from then on mirror them, so code that imports matplotlib later (``wsort bench --plots``) gets the real thing.

It also caches toppra's check of which solver packages are installed, and provides
:func:`time_optimal_speeds`: toppra's TOPPRA on its seidel solver wrapper, with the per-call set-up of
toppra's generic classes left out and the passes as tight loops (the same numbers).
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
from toppra._CythonUtils import _create_velocity_constraint  # noqa: E402
from toppra.constants import MAX_TRIES, SMALL, TINY  # noqa: E402
from toppra.interpolator import AbstractGeometricPath  # noqa: E402
from toppra.solverwrapper.cy_seidel_solverwrapper import seidelWrapper  # noqa: E402

# Every TOPPRA instance asks which solver packages are installed (``importlib.util.find_spec`` on each),
# ~0.7 ms per parametrization; the answer cannot change within a process.
toppra.solverwrapper.available_solvers = functools.cache(toppra.solverwrapper.available_solvers)


class JointLimitRows:
    """The joint velocity and acceleration limits as toppra's constraints give them to its seidel solver wrapper,
    built once per set of limits.

    Attributes:
        vlim: Velocity bounds [rad/s], shape (n, 2) (lower, upper), as ``JointVelocityConstraint.vlim``.
        F, g: The acceleration rows ``F [q'(s_i) u + q''(s_i) x; q'(s_{i+1}) u + q''(s_{i+1}) (x + 2 ds u)] <= g``
            of the interpolation scheme [rad/s^2], shapes (4n, 2n) and (4n,), as
            ``JointAccelerationConstraint.compute_constraint_params`` returns them.
    """

    def __init__(self, vmax: np.ndarray, amax: np.ndarray) -> None:
        v, a = np.asarray(vmax, dtype=float), np.asarray(amax, dtype=float)
        n = len(a)
        self.vlim = np.stack([-v, v], axis=1)
        # (JointAccelerationConstraint with alim = [-a, a]: F_single = [I; -I], g_single = [a; a], then
        # canlinear_colloc_to_interpolate(identical=True) puts them on the diagonal twice)
        F_single = np.zeros((2 * n, n))
        F_single[:n] = np.eye(n)
        F_single[n:] = -np.eye(n)
        g_single = np.concatenate([a, a])
        self.F = np.zeros((4 * n, 2 * n))
        self.F[:2 * n, :n] = F_single
        self.F[2 * n:, n:] = F_single
        self.g = np.concatenate([g_single, g_single])


class _Given(toppra.constraint.LinearConstraint):
    """A canonical linear constraint whose parameters at the gridpoints are already computed (the seidel
    wrapper asks each constraint for ``compute_constraint_params`` once, when it is built)."""

    def __init__(self, params: tuple[Any, ...], identical: bool) -> None:
        super().__init__()
        self.identical = identical
        self._params = params

    def compute_constraint_params(self, path: Any, gridpoints: np.ndarray, *args: Any, **kwargs: Any) -> Any:
        return self._params


class GridRows:
    """A path's acceleration-constraint coefficients at its TOPP-RA gridpoints, independent of the limits.

    ``canlinear_colloc_to_interpolate`` (what ``JointAccelerationConstraint`` with the interpolation scheme
    computes from ``q'(s)``, ``q''(s)`` at the gridpoints) written out for this one constraint, with the same
    arithmetic: each stage ``i`` also bounds the joint accelerations at ``s_{i+1}``, reached with
    ``x_{i+1} = x_i + 2 ds_i u_i``. Computed once per path, for all its parametrization attempts.

    Args:
        grid: Gridpoints [path units], shape (N + 1,), increasing strictly (else ``ValueError``).
        d1: ``q'(s)`` at ``grid`` [rad per path unit], shape (N + 1, n).
        d2: ``q''(s)`` at ``grid``, shape (N + 1, n).
    """

    def __init__(self, grid: np.ndarray, d1: np.ndarray, d2: np.ndarray) -> None:
        if np.any(grid[1:] <= grid[:-1]):
            raise ValueError("TOPP-RA gridpoints must increase strictly")  # (as toppra)
        self.grid, self.d1 = grid, d1
        n = d1.shape[1]
        deltas = np.diff(grid)
        a = np.zeros((len(grid), 2 * n))
        a[:, :n] = d1
        a[:-1, n:] = d1[1:] + 2 * deltas.reshape(-1, 1) * d2[1:]
        a[-1, n:] = a[-1, :n]
        b = np.zeros((len(grid), 2 * n))
        b[:, :n] = d2
        b[:-1, n:] = d2[1:]
        b[-1, n:] = b[-1, :n]
        self.a, self.b, self.c = a, b, np.zeros((len(grid), 2 * n))


def time_optimal_speeds(rows: GridRows, limits: JointLimitRows, sd_start: float, sd_end: float
                        ) -> np.ndarray | None:
    """TOPP-RA's path speeds ``sd`` [1/s] at the gridpoints between the end speeds ``sd_start``, ``sd_end``,
    or ``None`` when there is no parametrization.

    This is ``toppra.algorithm.TOPPRA([JointVelocityConstraint, JointAccelerationConstraint(Interpolation)],
    solver_wrapper="seidel").compute_parameterization(sd_start, sd_end)`` on a fresh instance, number for number:
    the same seidel solver wrapper (toppra's Cython LP solver, which does all the arithmetic that matters)
    gets the same constraint parameters (the velocity bounds from toppra's own ``_create_velocity_constraint``;
    :class:`GridRows` and :class:`JointLimitRows`, checked against toppra's in the tests) and makes the same
    solver calls with the same arguments in the same order (backward pass: ``compute_controllable_sets``,
    two LPs per stage; forward pass: ``_forward_step``, including toppra's retries with a slightly lower
    speed when an LP fails). What is left out is toppra's per-call set-up (constraint objects, grid checks,
    parametrizer look-up, per-step allocations, NaN scans and logging), which on these short problems costs
    as much as the solves. A failure returns ``None`` where toppra sets a failing return code. (The LPs stay
    toppra's: an exact replacement would have to repeat seidel's warm-started order of constraints to give
    the same last bits, and a Python one would be slower than the Cython call.)

    Args:
        rows: The path's coefficients at its gridpoints (:class:`GridRows`).
        limits: The joint limits (:class:`JointLimitRows`).
        sd_start, sd_end: Path speeds at the ends [1/s], >= 0 (else ``ValueError``).

    Returns:
        ``sd`` at the gridpoints, shape (N + 1,), or ``None``: uncontrollable (a backward LP without solution,
        which on a fresh toppra instance ends the same way, or a start speed outside the controllable set), or
        a forward LP that still fails after toppra's retries.
    """
    grid = rows.grid
    if sd_start < 0 or sd_end < 0:
        raise ValueError(f"path speeds must not be negative: ({sd_start}, {sd_end})")  # (as toppra)
    # (toppra's own helper, as JointVelocityConstraint.compute_constraint_params calls it: it works in single
    # precision, which only it reproduces)
    _a, _b, xb = _create_velocity_constraint(rows.d1, limits.vlim)
    xbound = np.array(xb)
    xbound[:, 0] = xb[:, 1]
    xbound[:, 1] = -xb[:, 0]
    vel = _Given((None, None, None, None, None, None, xbound), identical=False)
    acc = _Given((rows.a, rows.b, rows.c, limits.F, limits.g, None, None), identical=True)
    sw = seidelWrapper([vel, acc], None, grid, solve_lp1d=True)
    solve = sw.solve_stagewise_optim
    n = len(grid) - 1
    nan = math.nan
    # backward pass: the controllable sets K[i] = [lo[i], hi[i]] of squared speeds x = sd^2
    lo, hi = [0.0] * (n + 1), [0.0] * (n + 1)
    k_lo = k_hi = sd_end**2
    lo[n], hi[n] = k_lo, k_hi
    g_upper = np.array([1e-9, -1.0])
    g_lower = -g_upper
    for i in range(n - 1, -1, -1):
        x_upper = solve(i, None, g_upper, nan, nan, k_lo, k_hi)[1]
        x_lower = solve(i, None, g_lower, nan, nan, k_lo, k_hi)[1]
        if math.isnan(x_lower) or math.isnan(x_upper):
            return None  # (FailUncontrollable)
        k_lo, k_hi = (0.0 if x_lower < 0 else x_lower), x_upper  # as compute_controllable_sets clamps
        lo[i], hi[i] = k_lo, k_hi
    x = sd_start**2
    if x + SMALL < lo[0] or hi[0] + SMALL < x:
        return None  # (FailUncontrollable: the start speed is not controllable)
    # forward pass: the greedy fastest controllable speeds
    deltas = sw.get_deltas().tolist()
    xs = [x] + [0.0] * n
    g = np.array([0.0, -1.0])
    i = tries = 0
    while i < n:
        g[0] = -2 * deltas[i]
        u = solve(i, None, g, x, x, lo[i + 1], hi[i + 1])[0]
        if math.isnan(u):
            if tries >= MAX_TRIES:
                return None  # (ErrUnknown: toppra gives up and leaves NaN speeds)
            x = xs[i] = max(x - TINY, 0.999 * x)  # toppra's retry: a slightly lower speed
            tries += 1
            continue
        tries = 0
        x_next = x + 2 * deltas[i] * u
        x_next = max(x_next - TINY, 0.9999 * x_next)
        x = xs[i + 1] = min(hi[i + 1], max(lo[i + 1], x_next))
        i += 1
    return np.sqrt(np.array(xs))


__all__ = ["AbstractGeometricPath", "GridRows", "JointLimitRows", "time_optimal_speeds", "toppra"]
