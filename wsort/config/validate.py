"""Validating a YAML file's contents against a pydantic model, with one-line errors naming the file and key.

Every file kind is a frozen pydantic model that forbids unknown keys (:class:`FileModel`); :func:`load_model`
reads the file with ``yaml.safe_load`` (:func:`wsort.config.io.load_yaml`) and validates it. The first error
becomes a :class:`~wsort.errors.ConfigError` whose key is the dotted path inside the file, e.g.
``data/cell.yaml: simulation.solver_iteratons_gripping: unknown key; expected one of: rate_hz, ...``.
"""

from __future__ import annotations

import typing
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from wsort.config.io import load_yaml
from wsort.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


class FileModel(BaseModel):
    """Base of every model of a file (or part of one): frozen, unknown keys refused, no type coercion of
    strings into numbers (``strict`` would also refuse ints for floats, which YAML authors write freely)."""

    model_config = ConfigDict(frozen=True, extra="forbid", str_strip_whitespace=False)


def load_model(path: str | Path, model: type[M], data: Any = ...) -> M:
    """Read ``path`` (or validate ``data`` already read from it) into ``model``.

    Raises:
        ConfigError: The file is missing, unreadable, not YAML, empty, or does not match the model; the
            message names the file and the first offending key.
    """
    if data is ...:
        data = load_yaml(path)
        if data is None:
            raise ConfigError(path, None, "file is empty")
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise config_error(path, model, exc) from None


def config_error(path: str | Path, model: type[BaseModel], exc: ValidationError) -> ConfigError:
    """The first error of ``exc`` as one :class:`ConfigError` (file, dotted key, problem)."""
    err = exc.errors(include_url=False)[0]
    loc = [str(p) for p in err.get("loc", ()) if not _is_union_tag(p)]
    key = _dotted(err.get("loc", ()))
    kind = err.get("type", "")
    if kind == "extra_forbidden":
        known = _known_keys(model, list(err.get("loc", ()))[:-1])
        problem = "unknown key" + (f"; expected one of: {', '.join(known)}" if known else "")
    elif kind == "missing":
        problem = "missing"
    else:
        value = err.get("input")
        msg = str(err.get("msg", "invalid")).removeprefix("Value error, ")
        problem = f"{msg}, got {_short(value)}" if kind not in ("value_error", "assertion_error") else msg
    return ConfigError(path, key or (loc[0] if loc else None), problem)


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if _is_union_tag(part):
            continue
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _is_union_tag(part: Any) -> bool:
    """pydantic puts the chosen member of a tagged or plain union into ``loc`` (e.g. ``'two_finger'``,
    ``'list[float]'``, ``'function-after[...]'``): not a key of the file."""
    text = str(part)
    return isinstance(part, str) and ("[" in text or text in _UNION_TAGS)


_UNION_TAGS = {"two_finger", "suction", "float", "int", "str", "list", "tuple"}


def _known_keys(model: type[BaseModel], loc: list[Any]) -> list[str]:
    """The field names (YAML keys) of the model found by following ``loc`` through ``model``."""
    current: list[Any] = [model]
    for part in loc:
        if isinstance(part, int):
            continue
        if _is_union_tag(part):  # a tagged union's member: keep the model whose ``kind`` is the tag
            tagged = [m for m in current if _kind_of(m) == part]
            current = tagged or current
            continue
        current = [m for c in current for m in _field_models(c, str(part))]
        if not current:
            return []
    if len(current) > 1:
        current = [m for m in current if _kind_of(m) is None] or current[:1]
    return [f.alias or name for name, f in current[0].model_fields.items()] if current else []


def _field_models(model: Any, name: str) -> list[Any]:
    """The model types a field of ``model`` may hold (through Optional, unions, list, dict and tuple)."""
    field = model.model_fields.get(name) if isinstance(model, type) and issubclass(model, BaseModel) else None
    return _inner_models(field.annotation) if field is not None else []


def _inner_models(tp: Any) -> list[Any]:
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    return [m for arg in typing.get_args(tp) for m in _inner_models(arg)]


def _kind_of(model: Any) -> Any:
    field = model.model_fields.get("kind") if isinstance(model, type) and issubclass(model, BaseModel) else None
    return field.default if field is not None else None


def _short(value: Any, width: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= width else text[: width - 3] + "..."


__all__ = ["FileModel", "config_error", "load_model"]
