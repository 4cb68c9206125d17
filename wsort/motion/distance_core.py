"""The distance cores of a :class:`~wsort.motion.collision.CollisionScene`: the remembered-distance queries and
the conservative-advancement walk, in Python (:class:`PyDistances`, on pinocchio's distance queries: the
reference and the fallback) or compiled (``_distances.cpp``, coal from C++, built at install by
``hatch_build.py``). The scene decides which pairs exist and what they mean; a core only answers.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING, Protocol

import coal
import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from wsort.motion.arm_collision import ArmCollisionModel

ShapeSpec = tuple[str | float | np.ndarray, ...]  # a shape for the compiled core: its kind, then its parameters
PAIRWISE = 3  # Python core: a group of at most this many pairs is computed pair by pair (else: activated, one call)


class DistanceCore(Protocol):
    """The remembered-distance queries of a :class:`CollisionScene` (see its docstring)."""

    def clearance(self, q: np.ndarray) -> float: ...

    def in_collision(self, q: np.ndarray) -> bool: ...

    def contact(self, q: np.ndarray) -> int:
        """The model pair index of the closest penetrating pair (obstacle groups first), or -1."""
        ...

    def walk(self, qs: np.ndarray, cum: np.ndarray, floor: float) -> tuple[int, int, float]:
        """Conservative advancement over the grid ``qs`` (N, nq) with accumulated motion bounds ``cum`` (N,)
        [m]: the second half back from the end, then the first half from the start. Returns the index of the
        first grid point found colliding (-1: free), the clearances computed and the least one [m]."""
        ...


class PyDistances:
    """The distance core in Python, on pinocchio's distance queries: the reference and the fallback.

    A group of at most ``PAIRWISE`` pairs is computed pair by pair, a larger one with only its pairs
    active, in one call.
    """

    def __init__(self, arm: ArmCollisionModel, geom: pin.GeometryModel, masks: np.ndarray, group_of: list[int],
                 share: np.ndarray, lever: np.ndarray, n_env: int) -> None:
        self._model, self._data = arm.model, arm.model.createData()
        self._geom, self._gdata = geom, pin.GeometryData(geom)
        self._masks = masks
        self._group_of = group_of
        self._pairs_of: list[list[int]] = [[] for _ in range(len(share))]  # per group: its pairs in the model
        for k, i in enumerate(group_of):
            self._pairs_of[i].append(k)
        self._share, self._share_list = share, share.tolist()
        self._lever = lever
        self._n_env = n_env
        # the memory: per group, the configuration [rad] of its last query and its step clearance [m]
        # there (-inf: nothing known, or a penetration, which bounds nothing)
        self._q_at = np.zeros((len(share), arm.nq))
        self._c_at = np.full(len(share), -math.inf)
        self._touching = np.zeros(len(share), dtype=bool)  # the group penetrated at its last query

    def in_collision(self, q: np.ndarray) -> bool:
        need = self._lower_bounds(q) <= 0.0  # a group with a positive bound is separated
        # the groups that touched at their last query first, one by one (nearby queries often repeat it)
        for i in np.flatnonzero(need & self._touching).tolist():
            if self._compute(i, q)[1] <= 0.0:
                return True
            need[i] = False
        rest = np.flatnonzero(need)
        return len(rest) > 0 and self._least_distance(rest, q) <= 0.0

    def contact(self, q: np.ndarray) -> int:
        need = np.flatnonzero(self._lower_bounds(q) <= 0.0)  # a group with a positive bound is separated
        if len(need) > 1 and self._least_distance(need, q) > 0.0:  # one call first: usually nothing touches
            return -1
        hits = []
        for i in need.tolist():
            k, d = self._compute(i, q)
            if d <= 0.0:
                hits.append((i >= self._n_env, d, i, k))  # obstacle groups first, then the closest
        return min(hits)[3] if hits else -1

    def clearance(self, q: np.ndarray) -> float:
        lower = self._lower_bounds(q)
        order = np.argsort(lower, kind="stable").tolist()
        best = math.inf
        for i, bound in zip(order, lower[order].tolist(), strict=True):
            if bound >= best:
                break  # this group, and every later one, is no closer than the least step clearance found
            best = min(best, self._share_list[i] * self._compute(i, q)[1])
        return best

    def walk(self, qs: np.ndarray, cum: np.ndarray, floor: float) -> tuple[int, int, float]:
        fine = len(qs) - 1
        mid = fine // 2
        n_eval, lowest = 0, math.inf
        for i, stop, step in ((fine, mid, -1), (0, mid, 1)):
            while True:
                d = self.clearance(qs[i])
                n_eval += 1
                lowest = min(lowest, d)
                if d <= 0.0:
                    return i, n_eval, lowest
                if i == stop:
                    break
                # the furthest fine point (toward ``stop``) whose motion bound from here stays within the step
                reach = max(d, floor)
                if step > 0:
                    j = int(np.searchsorted(cum, cum[i] + reach, side="right")) - 1
                    i = min(max(j, i + 1), stop)
                else:
                    j = int(np.searchsorted(cum, cum[i] - reach, side="left"))
                    i = max(min(j, i - 1), stop)
        return -1, n_eval, lowest

    def _lower_bounds(self, q: np.ndarray) -> np.ndarray:
        """Place the geometry at ``q``; per group, a lower bound [m] on its step clearance from its memory."""
        pin.updateGeometryPlacements(self._model, self._data, self._geom, self._gdata, q)
        return self._c_at - np.einsum("ij,ij->i", np.abs(self._q_at - q), self._lever)

    def _least_distance(self, groups: np.ndarray, q: np.ndarray) -> float:
        """The least coal distance [m] over ``groups`` at ``q`` (placed there), in one call; when positive,
        remembered as a lower bound of each group's."""
        gd = self._gdata
        gd.setActiveCollisionPairs(self._geom, np.logical_or.reduce(self._masks[groups]))
        k = pin.computeDistances(self._geom, gd)
        d = float(gd.distanceResults[k].min_distance)
        if d > 0.0:
            self._q_at[groups] = q
            self._c_at[groups] = self._share[groups] * d
            self._touching[groups] = False
        else:  # the closest pair's group penetrates
            i = self._group_of[k]
            self._q_at[i] = q
            self._c_at[i] = -math.inf
            self._touching[i] = True
        return d

    def _compute(self, i: int, q: np.ndarray) -> tuple[int, float]:
        """Group ``i``'s closest pair and its coal distance [m] at ``q`` (placed there), remembered."""
        geom, gd = self._geom, self._gdata
        pairs = self._pairs_of[i]
        if len(pairs) <= PAIRWISE:  # a few pairs: one call each is cheaper than activating the group
            k, d = pairs[0], pin.computeDistance(geom, gd, pairs[0]).min_distance
            for j in pairs[1:]:
                dj = pin.computeDistance(geom, gd, j).min_distance
                if dj < d:
                    k, d = j, dj
        else:
            gd.setActiveCollisionPairs(geom, self._masks[i])
            k = pin.computeDistances(geom, gd)
            d = gd.distanceResults[k].min_distance
        d = float(d)
        self._q_at[i] = q
        self._c_at[i] = self._share_list[i] * d if d > 0.0 else -math.inf
        self._touching[i] = d <= 0.0
        return k, d


def coal_box(size: Sequence[float]) -> coal.Box:
    """A coal box of edges ``size`` [m] with its bounding box computed (coal's collision pre-filter uses it; a box
    built from Python without it can be missed by ``computeCollisions`` while ``computeDistances`` sees it)."""
    b = coal.Box(*size)
    b.computeLocalAABB()
    return b


@dataclass(frozen=True)
class CoreObjects:
    """A scene's geometry as the compiled distance core takes it (the objects of its geometry model, in order).

    Attributes:
        parents: Per object, its joint (0: fixed in the base frame), shape (n,).
        placements: Per object, its pose in its joint's frame, shape (n, 4, 4).
        shapes: Per object, ``("box", sx, sy, sz)``, ``("cylinder", r, length)``, ... [m], ``("convex",
            vertices (n, 3) [m], triangles (m, 3))``, or such a shape built once (:func:`core_shape`) (``None``:
            a shape the compiled core does not know).
        first, second: The model's collision pairs, in its order, shape (n_pairs,) each.
    """

    parents: np.ndarray
    placements: np.ndarray
    shapes: list[ShapeSpec | object | None]
    first: np.ndarray
    second: np.ndarray


def distance_core(arm: ArmCollisionModel, geom: Callable[[], pin.GeometryModel], objects: CoreObjects,
                  masks: np.ndarray, group_of: list[int], share: np.ndarray, lever: np.ndarray, n_env: int,
                  core: str) -> DistanceCore:
    """The compiled core for this scene when ``core`` allows it and it can be used, else the Python one.

    ``geom`` makes the scene's pinocchio geometry model, which only the Python core uses (building it is most
    of a scene's construction when the compiled core is used).
    """
    if core not in ("auto", "compiled", "python"):
        raise ValueError(f"distance core {core!r}: expected auto, compiled or python")
    if core == "python":
        return PyDistances(arm, geom(), masks, group_of, share, lever, n_env)
    why = compiled_core_unavailable()
    if why is None and any(s is None for s in objects.shapes):
        why = "the geometry has shapes other than boxes, cylinders, spheres, capsules and convex hulls"
    if why is not None:
        if core == "compiled":
            raise RuntimeError(f"the compiled distance core cannot be used: {why}")
        return PyDistances(arm, geom(), masks, group_of, share, lever, n_env)
    return _compiled.Distances(  # type: ignore[union-attr]
        arm.joint_parents, arm.joint_placements, arm.joint_axes, objects.parents, objects.placements, objects.shapes,
        objects.first, objects.second, np.array(group_of, dtype=int), share, np.ascontiguousarray(lever), n_env)


def _import_compiled() -> tuple[ModuleType | None, str | None]:
    try:
        from wsort.motion import _distances  # type: ignore[attr-defined]
    except ImportError as exc:
        return None, f"wsort.motion._distances did not import ({exc}); reinstall wsort with a C++ compiler"
    if coal.__version__ != _distances.COAL_VERSION:
        return None, f"built against coal {_distances.COAL_VERSION}, but coal {coal.__version__} is loaded"
    return _distances, None


_compiled, _compiled_why = _import_compiled()


def compiled_core_unavailable() -> str | None:
    """Why the compiled distance core cannot be used, or ``None`` when it can."""
    return _compiled_why


def shape_spec(g: coal.CollisionGeometry) -> ShapeSpec | None:
    """The compiled core's description of a coal primitive (full lengths [m]) or convex hull, ``None`` for other
    shapes."""
    if isinstance(g, coal.Box):
        return ("box", *(2.0 * np.asarray(g.halfSide)).tolist())
    if isinstance(g, coal.Cylinder):
        return ("cylinder", float(g.radius), 2.0 * float(g.halfLength))
    if isinstance(g, coal.Capsule):
        return ("capsule", float(g.radius), 2.0 * float(g.halfLength))
    if isinstance(g, coal.Sphere):
        return ("sphere", float(g.radius))
    if isinstance(g, coal.Convex):  # vertices (n, 3) [m] and triangles (m, 3)
        triangles = [g.polygons(i) for i in range(g.num_polygons)]
        return ("convex", np.array(g.points(), dtype=float),
                np.array([[t[0], t[1], t[2]] for t in triangles], dtype=np.int64).reshape(-1, 3))
    return None


def core_shape(spec: ShapeSpec | None) -> ShapeSpec | object | None:
    """``spec`` as scenes hand it to the compiled core: built there once (``_distances.Shape``, shared by every
    scene of the arm: building a hull's neighbour lists took ~2 ms per Panda scene, and even a box built per
    scene was a tenth of a scene's construction), ``None`` as it is."""
    return None if spec is None else shared_shape(spec)


def shared_shape(spec: ShapeSpec) -> ShapeSpec | object:
    """The compiled core's shape built from ``spec`` once, for any number of scenes (``_distances.Shape``), or
    ``spec`` itself when the compiled core is not there."""
    return spec if _compiled is None else _compiled.Shape(spec)


def relative_levers(levers: np.ndarray, moves: np.ndarray, pairs: Sequence[tuple[int, int]]) -> np.ndarray:
    """Per pair and joint, a bound [m per rad] on how fast the distance between the pair's objects
    changes, shape (n_pairs, nq), from the objects' ``levers`` (:meth:`ArmCollisionModel.object_lever`)
    and which joints move them (``moves``, shape (n_objects, nq)).

    Joints that carry both objects move them together and do not change it (in the frame of their
    deepest common joint only the joints below it move either): each object contributes its lever of
    the joints that move it but not the other.
    """
    a, b = np.array(pairs, dtype=int).reshape(-1, 2).T
    return np.where(moves[a] != moves[b], levers[a] + levers[b], 0.0)


