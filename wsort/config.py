"""Typed loading and saving of wsort's YAML files.

Every YAML file is read here with ``yaml.safe_load`` into frozen dataclasses and validated; an error names
the file and the dotted key and says what was expected. Writes are atomic: a temporary file in the same
folder, then a rename, so an existing file is never left half-written.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeAlias

import yaml

from wsort.errors import ConfigError
from wsort.resources import data_path, resolve

# --------------------------------------------------------------------------------------------- reading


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


# builtins under other names: Node's methods str/int/float/bool shadow them in its annotations
_Str: TypeAlias = str
_Int: TypeAlias = int
_Float: TypeAlias = float
_Bool: TypeAlias = bool


class Node:
    """A mapping read from a YAML file, with typed accessors whose errors name the file and key."""

    def __init__(self, data: Any, path: _Str | Path, key: _Str = "") -> None:
        self.path = str(path)
        self.key = key
        if not isinstance(data, Mapping):
            raise ConfigError(self.path, key or None, f"expected a mapping, got {_kind(data)}")
        self.data: Mapping[str, Any] = data

    @classmethod
    def load(cls, path: _Str | Path) -> Node:
        """Load a file whose top level is a mapping."""
        data = load_yaml(path)
        if data is None:
            raise ConfigError(path, None, "file is empty")
        return cls(data, path)

    def _k(self, key: _Str) -> _Str:
        return f"{self.key}.{key}" if self.key else key

    def error(self, key: _Str | None, problem: _Str) -> ConfigError:
        """An error about ``key`` of this node (``None``: the node itself)."""
        return ConfigError(self.path, self._k(key) if key else (self.key or None), problem)

    def has(self, key: _Str) -> _Bool:
        return key in self.data and self.data[key] is not None

    def raw(self, key: _Str, default: Any = ...) -> Any:
        if key not in self.data or self.data[key] is None:
            if default is ...:
                raise self.error(key, "missing")
            return default
        return self.data[key]

    def keys(self) -> Iterator[_Str]:
        return iter(str(k) for k in self.data)

    def node(self, key: _Str) -> Node:
        return Node(self.raw(key), self.path, self._k(key))

    def nodes(self, key: _Str) -> list[Node]:
        seq = self.raw(key)
        if not isinstance(seq, list):
            raise self.error(key, f"expected a list, got {_kind(seq)}")
        return [Node(item, self.path, f"{self._k(key)}[{i}]") for i, item in enumerate(seq)]

    def float(self, key: _Str, default: _Float | None = None, *, lo: _Float | None = None,
              hi: _Float | None = None) -> _Float:
        value = self.raw(key, default if default is not None else ...)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.error(key, f"expected a number, got {value!r}")
        _check_range(self, key, float(value), lo, hi)
        return float(value)

    def int(self, key: _Str, default: _Int | None = None, *, lo: _Int | None = None,
            hi: _Int | None = None) -> _Int:
        value = self.raw(key, default if default is not None else ...)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {value!r}")
        _check_range(self, key, value, lo, hi)
        return int(value)

    def str(self, key: _Str, default: _Str | None = None, *, choices: Sequence[_Str] | None = None) -> _Str:
        value = self.raw(key, default if default is not None else ...)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {value!r}")
        if choices is not None and value not in choices:
            raise self.error(key, f"{value!r} is not one of: {', '.join(choices)}")
        return value

    def bool(self, key: _Str, default: _Bool | None = None) -> _Bool:
        value = self.raw(key, default if default is not None else ...)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {value!r}")
        return value

    def vec(self, key: _Str, n: _Int | None = None, default: Sequence[_Float] | None = None) -> tuple[_Float, ...]:
        value = self.raw(key, default if default is not None else ...)
        ok = isinstance(value, (list, tuple)) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
        if not ok or (n is not None and len(value) != n):
            want = f"a list of {n} numbers" if n is not None else "a list of numbers"
            raise self.error(key, f"expected {want}, got {value!r}")
        return tuple(float(v) for v in value)

    def interval(self, key: _Str) -> tuple[_Float, _Float]:
        lo, hi = self.vec(key, 2)
        if not lo < hi:
            raise self.error(key, f"expected [low, high] with low < high, got [{lo}, {hi}]")
        return lo, hi

    def strs(self, key: _Str, default: Sequence[_Str] | None = None) -> tuple[_Str, ...]:
        value = self.raw(key, default if default is not None else ...)
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.error(key, f"expected a list of strings, got {value!r}")
        return tuple(value)

    def version(self, supported: _Int = 1) -> _Int:
        v = self.int("version", supported)
        if v != supported:
            raise self.error("version", f"unsupported version {v} (this wsort reads version {supported})")
        return v


def _kind(value: Any) -> str:
    return "nothing" if value is None else type(value).__name__


def _check_range(node: Node, key: str, value: float, lo: float | None, hi: float | None) -> None:
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        rng = f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]"
        raise node.error(key, f"{value} is out of range {rng}")


# --------------------------------------------------------------------------------------------- writing


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    Raises:
        InputError: The folder does not exist or cannot be written.
    """
    from wsort.errors import InputError

    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{p}: output folder {folder} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise InputError(f"{p}: cannot write to folder {folder} ({exc.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, p)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(f"{p}: cannot write ({exc.strerror})") from None
    return p


def atomic_write_text(path: str | Path, text: str) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"))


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


# --------------------------------------------------------------------------------------------- cell


@dataclass(frozen=True)
class Box2D:
    """An axis-aligned rectangle on the table, in metres in the base frame."""

    x: tuple[float, float]
    y: tuple[float, float]

    @property
    def center(self) -> tuple[float, float]:
        return ((self.x[0] + self.x[1]) / 2, (self.y[0] + self.y[1]) / 2)

    @property
    def size(self) -> tuple[float, float]:
        return (self.x[1] - self.x[0], self.y[1] - self.y[0])

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True when (x, y) lies inside, at least ``margin`` metres from every edge."""
        return (self.x[0] + margin <= x <= self.x[1] - margin) and (self.y[0] + margin <= y <= self.y[1] - margin)


@dataclass(frozen=True)
class Pad:
    """A placement area of one colour."""

    color: str
    area: Box2D


@dataclass(frozen=True)
class CameraSpec:
    width: int  # [px]
    height: int  # [px]
    hfov_deg: float  # horizontal field of view [deg]
    near: float  # [m]
    far: float  # [m]


@dataclass(frozen=True)
class Limits:
    """Per-joint motion limits of the arm joints."""

    velocity: tuple[float, ...]  # [rad/s]
    acceleration: tuple[float, ...]  # [rad/s^2]


@dataclass(frozen=True)
class CubeSpec:
    edge: float  # [m]
    mass: float  # [kg]
    lateral_friction: float
    rolling_friction: float
    spinning_friction: float


@dataclass(frozen=True)
class GripperSpec:
    open_gap: float  # pad-to-pad opening while approaching [m]
    actuation_time: float  # time to close or open [s]
    force: float  # finger force limit [N]


@dataclass(frozen=True)
class RobotSpec:
    """A robot as data: data/robots/<name>.yaml."""

    name: str
    urdf: Path
    arm_joints: tuple[str, ...]
    finger_joints: tuple[str, ...]
    finger_sign: tuple[float, ...]
    finger_pad_offset: float  # [m]
    tool_frame: str
    camera_frame: str
    camera_link: str
    home: tuple[float, ...]  # [rad]
    ik_seeds: tuple[tuple[float, ...], ...]  # [rad]

    def finger_positions(self, gap: float) -> list[float]:
        """Finger joint positions [m] for a pad-to-pad opening ``gap`` [m]."""
        return [s * (gap / 2 + self.finger_pad_offset) for s in self.finger_sign]


@dataclass(frozen=True)
class Cell:
    """The sorting cell (data/cell.yaml)."""

    source: Path
    robot: RobotSpec
    table: Box2D
    table_thickness: float
    table_rgba: tuple[float, ...]
    footprint: Box2D
    recognition_area: Box2D
    colors: dict[str, tuple[float, ...]]
    pads: dict[str, Pad]
    pad_thickness: float
    pad_color_scale: float
    cube: CubeSpec
    points: dict[str, tuple[float, float]]
    capture_position: tuple[float, float, float]  # [m]
    capture_yaw_deg: float
    camera: CameraSpec
    limits: Limits
    gripper: GripperSpec
    sim_rate_hz: float
    solver_iterations: int  # physics solver iterations per step, arm moving free
    solver_iterations_gripping: int  # ... while the fingers close on or hold a cube

    def with_limits(self, velocity: float | Sequence[float] | None = None,
                    acceleration: float | Sequence[float] | None = None) -> Cell:
        """A copy with overridden arm limits (a scalar applies to every joint)."""
        import dataclasses

        n = len(self.robot.arm_joints)

        def expand(v: float | Sequence[float] | None, old: tuple[float, ...], name: str) -> tuple[float, ...]:
            if v is None:
                return old
            vals = (float(v),) * n if isinstance(v, (int, float)) else tuple(float(x) for x in v)
            if len(vals) != n or not all(x > 0 and math.isfinite(x) for x in vals):
                from wsort.errors import InputError
                raise InputError(f"--{name}: expected one positive number or {n} comma-separated ones")
            return vals

        limits = Limits(expand(velocity, self.limits.velocity, "vmax"),
                        expand(acceleration, self.limits.acceleration, "amax"))
        return dataclasses.replace(self, limits=limits)


def load_robot(name_or_path: str | Path) -> RobotSpec:
    """Load data/robots/<name>.yaml (or a path to such a file)."""
    p = Path(name_or_path)
    path = p if p.suffix in (".yaml", ".yml") else data_path("robots", f"{name_or_path}.yaml")
    if not path.exists() and p.suffix not in (".yaml", ".yml"):
        known = sorted(f.stem for f in data_path("robots").glob("*.yaml"))
        raise ConfigError(path, None, f"unknown robot {name_or_path!r}; known robots: {', '.join(known)}")
    n = Node.load(path)
    n.version()
    arm = n.strs("arm_joints")
    fingers = n.strs("finger_joints")
    urdf = resolve(n.str("urdf"))
    if not urdf.exists():
        raise n.error("urdf", f"file {urdf} does not exist")
    home = n.vec("home", len(arm))
    seeds = tuple(_vec_item(n, "ik_seeds", i, s, len(arm))
                  for i, s in enumerate(n.raw("ik_seeds")))
    return RobotSpec(
        name=n.str("name"), urdf=urdf, arm_joints=arm, finger_joints=fingers,
        finger_sign=n.vec("finger_sign", len(fingers)), finger_pad_offset=n.float("finger_pad_offset", lo=0),
        tool_frame=n.str("tool_frame"), camera_frame=n.str("camera_frame"), camera_link=n.str("camera_link"),
        home=home, ik_seeds=seeds,
    )


def _vec_item(n: Node, key: str, i: int, value: Any, size: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != size or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        raise n.error(f"{key}[{i}]", f"expected a list of {size} numbers, got {value!r}")
    return tuple(float(v) for v in value)


def _box(n: Node, key: str) -> Box2D:
    b = n.node(key)
    return Box2D(b.interval("x"), b.interval("y"))


def load_cell(path: str | Path | None = None) -> Cell:
    """Load the cell description (default: data/cell.yaml)."""
    path = Path(path) if path is not None else data_path("cell.yaml")
    n = Node.load(path)
    n.version()
    robot = load_robot(n.str("robot"))
    colors: dict[str, tuple[float, ...]] = {}
    cn = n.node("colors")
    for name in cn.keys():
        colors[name] = cn.node(name).vec("rgba", 4)
    pads: dict[str, Pad] = {}
    pn = n.node("pads")
    for name in pn.keys():
        if name not in colors:
            raise pn.error(name, f"pad colour {name!r} is not in colors ({', '.join(colors)})")
        p = pn.node(name)
        (cx, cy), (sx, sy) = p.vec("center", 2), p.vec("size", 2)
        pads[name] = Pad(name, Box2D((cx - sx / 2, cx + sx / 2), (cy - sy / 2, cy + sy / 2)))
    points = {}
    ptn = n.node("points")
    for name in ptn.keys():
        x, y = ptn.vec(name, 2)
        points[name] = (x, y)
    cube = n.node("cube")
    cam = n.node("camera")
    lim = n.node("limits")
    nj = len(robot.arm_joints)

    def per_joint(key: str) -> tuple[float, ...]:
        v = lim.raw(key)
        if isinstance(v, list):
            vals = lim.vec(key, nj)
        else:
            vals = (lim.float(key),) * nj
        if not all(x > 0 for x in vals):
            raise lim.error(key, "expected positive values")
        return vals

    grip = n.node("gripper")
    sim = n.node("simulation")
    cap = n.node("capture_pose")
    px, py, pz = cap.vec("position", 3)
    return Cell(
        source=path, robot=robot, table=_box(n, "table"), table_thickness=n.node("table").float("thickness", lo=0),
        table_rgba=n.node("table").vec("rgba", 4), footprint=_box(n, "footprint"),
        recognition_area=_box(n, "recognition_area"), colors=colors, pads=pads,
        pad_thickness=n.float("pad_thickness", lo=0), pad_color_scale=n.float("pad_color_scale", 1.0, lo=0, hi=1),
        cube=CubeSpec(cube.float("edge", lo=0.001), cube.float("mass", lo=1e-5), cube.float("lateral_friction", lo=0),
                      cube.float("rolling_friction", lo=0), cube.float("spinning_friction", lo=0)),
        points=points, capture_position=(px, py, pz), capture_yaw_deg=cap.float("yaw_deg", 0.0),
        camera=CameraSpec(cam.int("width", lo=16), cam.int("height", lo=16), cam.float("hfov_deg", lo=1, hi=179),
                          cam.float("near", lo=1e-4), cam.float("far", lo=0.01)),
        limits=Limits(per_joint("velocity"), per_joint("acceleration")),
        gripper=GripperSpec(grip.float("open_gap", lo=0), grip.float("actuation_time", lo=0),
                            grip.float("force", lo=0)),
        sim_rate_hz=sim.float("rate_hz", lo=60), solver_iterations=sim.int("solver_iterations", 50, lo=1),
        solver_iterations_gripping=sim.int("solver_iterations_gripping", 500, lo=1),
    )


# --------------------------------------------------------------------------------------------- scenarios


@dataclass(frozen=True)
class CubePlacement:
    """A cube to place: colour, table position [m], yaw [rad]."""

    color: str
    x: float
    y: float
    yaw: float = 0.0


@dataclass(frozen=True)
class Scenario:
    """A cube placement scenario (data/scenarios.yaml)."""

    name: str
    description: str
    mode: str  # "all" | "sequential" | "random"
    cubes: tuple[CubePlacement, ...] = ()
    count: int = 3
    colors: tuple[str, ...] = ()
    min_gap: float = 0.015  # [m]
    border: float = 0.02  # [m]


SCENARIO_MODES = ("all", "sequential", "random")


def load_scenarios(cell: Cell, path: str | Path | None = None) -> dict[str, Scenario]:
    path = Path(path) if path is not None else data_path("scenarios.yaml")
    n = Node.load(path)
    n.version()
    out: dict[str, Scenario] = {}
    sn = n.node("scenarios")
    for name in sn.keys():
        s = sn.node(name)
        mode = s.str("mode", choices=SCENARIO_MODES)
        cubes = []
        if mode != "random":
            for c in s.nodes("cubes"):
                color = c.str("color", choices=tuple(cell.colors))
                if c.has("at"):
                    at = c.str("at", choices=tuple(cell.points))
                    x, y = cell.points[at]
                else:
                    x, y = c.vec("xy", 2)
                cubes.append(CubePlacement(color, x, y, math.radians(c.float("yaw_deg", 0.0))))
        colors = s.strs("colors", tuple(cell.colors)) if mode == "random" else ()
        for i, col in enumerate(colors):
            if col not in cell.colors:
                raise s.error(f"colors[{i}]", f"{col!r} is not one of: {', '.join(cell.colors)}")
        out[name] = Scenario(name=name, description=s.str("description", ""), mode=mode, cubes=tuple(cubes),
                             count=s.int("count", 3, lo=1), colors=colors,
                             min_gap=s.float("min_gap", 0.015, lo=0), border=s.float("border", 0.02, lo=0))
    return out


def get_scenario(cell: Cell, name: str) -> Scenario:
    from wsort.errors import InputError

    scenarios = load_scenarios(cell)
    if name not in scenarios:
        raise InputError(f"--scenario: unknown scenario {name!r}; known: {', '.join(scenarios)}")
    return scenarios[name]


# --------------------------------------------------------------------------------------------- lighting


@dataclass(frozen=True)
class Lighting:
    """A lighting preset for the renderer (data/lighting.yaml)."""

    name: str
    direction: tuple[float, float, float]  # towards the light, base frame
    color: tuple[float, float, float]  # RGB in [0, 1]
    ambient: float
    diffuse: float
    specular: float


def load_lighting(name: str, path: str | Path | None = None) -> Lighting:
    from wsort.errors import InputError

    path = Path(path) if path is not None else data_path("lighting.yaml")
    n = Node.load(path)
    n.version()
    presets = n.node("presets")
    if name not in presets.data:
        raise InputError(f"--lighting: unknown preset {name!r}; known: {', '.join(presets.keys())}")
    p = presets.node(name)
    d = p.vec("direction", 3)
    c = p.vec("color", 3)
    return Lighting(name, (d[0], d[1], d[2]), (c[0], c[1], c[2]), p.float("ambient", lo=0),
                    p.float("diffuse", lo=0), p.float("specular", lo=0))


def lighting_names(path: str | Path | None = None) -> list[str]:
    n = Node.load(Path(path) if path is not None else data_path("lighting.yaml"))
    return list(n.node("presets").keys())


def parse_float_list(text: str, option: str, n: int | None = None) -> list[float]:
    """Parse ``"a,b,c"`` from a command-line option, naming the option on error."""
    from wsort.errors import InputError

    try:
        vals = [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise InputError(f"{option}: expected comma-separated numbers, got {text!r}") from None
    if n is not None and len(vals) != n:
        raise InputError(f"{option}: expected {n} comma-separated numbers, got {text!r}")
    return vals
