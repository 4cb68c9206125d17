"""A mapping read from a YAML file, with typed accessors whose errors name the file and key."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeAlias

from wsort.config.io import load_yaml
from wsort.errors import ConfigError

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


