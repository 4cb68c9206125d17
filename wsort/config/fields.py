"""Field types shared by the file models: numbers that stay numbers, fixed-length vectors, intervals, matrices.

pydantic's lax mode turns ``"0.02"`` into 0.02 and ``yes`` into 1.0; a YAML author who quoted a number or
wrote a boolean made a mistake, so these types are strict (an integer is still accepted for a float, as YAML
authors write ``1`` for ``1.0``), and refuse NaN and infinity. Every vector, interval and matrix type checks
its whole value at once, so its error reads ``expected a list of 3 numbers, got [1, 2]`` rather than one
complaint per missing item.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import AllowInfNan, BeforeValidator, Field, Strict

Number = Annotated[float, Strict(), AllowInfNan(False)]
"""A finite number (an integer is accepted, a string or a boolean is not)."""
NonNegative = Annotated[float, Strict(), AllowInfNan(False), Field(ge=0)]
"""A finite number >= 0."""
Positive = Annotated[float, Strict(), AllowInfNan(False), Field(gt=0)]
"""A finite number > 0."""
Fraction = Annotated[float, Strict(), AllowInfNan(False), Field(ge=0, le=1)]
"""A finite number in [0, 1] (a colour channel, a scale)."""
Integer = Annotated[int, Strict()]
"""An integer (not a boolean, not a float)."""
PositiveInteger = Annotated[int, Strict(), Field(ge=1)]
"""An integer >= 1."""
Text = Annotated[str, Strict()]
"""A string."""
Name = Annotated[str, Strict(), Field(min_length=1)]
"""A non-empty string: the name of a colour, a point, a scenario, a preset."""


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _numbers(n: int | None, lo: float | None = None, hi: float | None = None, positive: bool = False) -> Any:
    """A validator: a list of ``n`` finite numbers (any length when ``None``), each in [lo, hi] (or > 0)."""
    count = f"{n} " if n is not None else ""
    rng = " > 0" if positive else (f" in [{lo}, {hi}]" if lo is not None and hi is not None else "")
    want = f"expected a list of {count}numbers{rng}"

    def check(value: Any) -> tuple[float, ...]:
        if (not isinstance(value, (list, tuple)) or (n is not None and len(value) != n)
                or not all(_is_number(v) for v in value)):
            raise ValueError(f"{want}, got {_short(value)}")
        if (positive and not all(v > 0 for v in value)) or (lo is not None and not all(v >= lo for v in value)) or (
                hi is not None and not all(v <= hi for v in value)):
            raise ValueError(f"{want}, got {_short(value)}")
        return tuple(float(v) for v in value)

    return check


def _interval(value: Any) -> tuple[float, float]:
    lo, hi = _numbers(2)(value)
    if not lo < hi:
        raise ValueError(f"expected [low, high] with low < high, got [{lo}, {hi}]")
    return lo, hi


def _matrix(rows: int, cols: int) -> Any:
    """A validator: a list of ``rows`` lists of ``cols`` finite numbers."""

    def check(value: Any) -> tuple[tuple[float, ...], ...]:
        if (not isinstance(value, (list, tuple)) or len(value) != rows or not all(
                isinstance(r, (list, tuple)) and len(r) == cols and all(_is_number(v) for v in r) for r in value)):
            raise ValueError(f"expected a {rows}x{cols} matrix (a list of {rows} lists of {cols} numbers), "
                             f"got {_short(value)}")
        return tuple(tuple(float(v) for v in r) for r in value)

    return check


def _version(supported: int) -> Any:
    """A validator: exactly ``supported``, with a message saying which version this wsort reads."""

    def check(value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"expected an integer, got {_short(value)}")
        if value != supported:
            raise ValueError(f"unsupported version {value} (this wsort reads version {supported})")
        return value

    return check


Vector = Annotated[tuple[float, ...], BeforeValidator(_numbers(None))]
"""A list of finite numbers, any length (e.g. joint values [rad])."""
Vector2 = Annotated[tuple[float, ...], BeforeValidator(_numbers(2))]
"""A list of 2 finite numbers (e.g. a table position [m])."""
Vector3 = Annotated[tuple[float, ...], BeforeValidator(_numbers(3))]
"""A list of 3 finite numbers (e.g. a position [m] or a direction)."""
Size2 = Annotated[tuple[float, ...], BeforeValidator(_numbers(2, positive=True))]
"""A list of 2 numbers > 0 (e.g. a rectangle's size [m])."""
Rgb = Annotated[tuple[float, ...], BeforeValidator(_numbers(3, 0.0, 1.0))]
"""Red, green, blue, each in [0, 1]."""
Rgba = Annotated[tuple[float, ...], BeforeValidator(_numbers(4, 0.0, 1.0))]
"""Red, green, blue, alpha, each in [0, 1]."""
Interval = Annotated[tuple[float, float], BeforeValidator(_interval)]
"""``[low, high]`` with low < high (e.g. a table extent [m])."""
Matrix3x3 = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_matrix(3, 3))]
"""A 3x3 matrix: a list of 3 rows of 3 numbers (e.g. camera intrinsics K [px])."""
Matrix4x4 = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_matrix(4, 4))]
"""A 4x4 matrix: a list of 4 rows of 4 numbers (a homogeneous transform, translation [m])."""
Version1 = Annotated[int, BeforeValidator(_version(1))]
"""A file's ``version: 1``."""


def _short(value: Any, width: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= width else text[: width - 3] + "..."


__all__ = [
    "Fraction",
    "Integer",
    "Interval",
    "Matrix3x3",
    "Matrix4x4",
    "Name",
    "NonNegative",
    "Number",
    "Positive",
    "PositiveInteger",
    "Rgb",
    "Rgba",
    "Size2",
    "Text",
    "Vector",
    "Vector2",
    "Vector3",
    "Version1",
]
