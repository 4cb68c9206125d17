"""Validating a YAML file's contents against a pydantic model, with one-line errors naming the file and key.

Every file kind is a frozen pydantic model that forbids unknown keys (:class:`FileModel`); :func:`load_model`
reads the file with ``yaml.safe_load`` (:func:`wsort.config.io.load_yaml`) and validates it. The first error
becomes a :class:`~wsort.errors.ConfigError` whose key is the dotted path inside the file, e.g.
``data/cell.yaml: simulation.solver_iteratons_gripping: unknown key; expected one of: rate_hz, ...``.
"""

from __future__ import annotations

import collections.abc
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

from wsort.config.io import load_yaml
from wsort.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


class FileModel(BaseModel):
    """Base of every model of a file (or part of one): frozen, unknown keys refused.

    pydantic's lax mode would turn ``"0.02"`` into a number and ``yes`` into 1; fields typed with
    :mod:`wsort.config.fields` (``Number``, ``Integer``, ``Text``, vectors, ...) refuse that, one field at a
    time (a model-wide ``strict`` would also refuse YAML lists for tuples).
    """

    model_config = ConfigDict(frozen=True, extra="forbid", str_strip_whitespace=False)


class KeyProblem(ValueError):
    """A model validator's complaint about one key below the model being validated.

    Raise it (instead of a plain ``ValueError``) from a ``model_validator`` to have the error name that key:
    ``KeyProblem("pads.pink", "not in colors")`` inside the cell's model reads
    ``data/cell.yaml: pads.pink: not in colors``.

    Attributes:
        key: Dotted key relative to the model that raised it.
        problem: What is wrong, and what was expected.
    """

    def __init__(self, key: str, problem: str) -> None:
        super().__init__(problem)
        self.key = key
        self.problem = problem


def load_model(path: str | Path, model: type[M], data: Any = ..., context: dict[str, Any] | None = None) -> M:
    """Read ``path`` (or validate ``data`` already read from it) into ``model``.

    Args:
        context: Handed to the model's validators (``info.context``), e.g. the cell's colours for a scenario.

    Raises:
        ConfigError: The file is missing, unreadable, not YAML, empty, or does not match the model; the
            message names the file and the first offending key.
    """
    if data is ...:
        data = load_yaml(path)
        if data is None:
            raise ConfigError(path, None, "file is empty")
    try:
        return model.model_validate(data, context=context)
    except ValidationError as exc:
        raise config_error(path, model, exc) from None


# what a pydantic error type expected, in the words of the rest of wsort's messages
_EXPECTED = {
    "bool_parsing": "true or false", "bool_type": "true or false",
    "dict_type": "a mapping", "model_type": "a mapping", "model_attributes_type": "a mapping",
    "finite_number": "a finite number", "float_parsing": "a number", "float_type": "a number",
    "int_from_float": "an integer", "int_parsing": "an integer", "int_type": "an integer",
    "list_type": "a list", "tuple_type": "a list", "string_type": "a string", "none_required": "nothing (null)",
}


def config_error(path: str | Path, model: type[BaseModel], exc: ValidationError) -> ConfigError:
    """The first error of ``exc`` as one :class:`ConfigError` (file, dotted key, problem)."""
    err = exc.errors(include_url=False)[0]
    raw_loc = tuple(err.get("loc", ()))
    kind = err.get("type", "")
    value = err.get("input")
    ctx = err.get("ctx") or {}
    if kind == "invalid_key":  # a model's key that is not a string
        return ConfigError(path, _dotted(raw_loc[:-1]) or None, f"the key {raw_loc[-1]!r} is not a string")
    if raw_loc and raw_loc[-1] == "[key]":  # a mapping's key (not its value) is wrong
        key = _dotted(raw_loc[:-2])
        want = _EXPECTED.get(kind, "valid")
        return ConfigError(path, key or None, f"the key {_short(value)} is not {want}")
    key = _dotted(raw_loc)
    cause = ctx.get("error")
    if isinstance(cause, KeyProblem):
        return ConfigError(path, ".".join(k for k in (key, cause.key) if k) or None, cause.problem)
    if kind == "extra_forbidden":
        known = _known_keys(model, list(raw_loc)[:-1])
        problem = "unknown key" + (f"; expected one of: {', '.join(known)}" if known else "")
    elif kind == "missing" and raw_loc and isinstance(raw_loc[-1], int):  # a fixed-length list is too short
        key = _dotted(raw_loc[:-1])
        problem = f"too few entries, got {_short(value)}"
    elif kind == "missing":
        problem = "missing"
    elif kind in _EXPECTED:
        problem = f"expected {_EXPECTED[kind]}, got {_short(value)}"
    elif kind == "literal_error":
        problem = f"{_short(value)} is not one of: {_choices(str(ctx.get('expected', '')))}"
    elif kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        bound = {"greater_than": "> ", "greater_than_equal": ">= ", "less_than": "< ", "less_than_equal": "<= "}[kind]
        limit = next(iter(v for k, v in ctx.items() if k in ("gt", "ge", "lt", "le")), "?")
        problem = f"expected a value {bound}{limit}, got {_short(value)}"
    elif kind in ("too_short", "too_long"):
        problem = f"{_short(value)} has {ctx.get('actual_length', '?')} entries; " + (
            f"expected at least {ctx.get('min_length')}" if kind == "too_short" else f"expected at most {ctx.get('max_length')}")
    elif kind in ("value_error", "assertion_error"):
        problem = str(err.get("msg", "invalid")).removeprefix("Value error, ").removeprefix("Assertion failed, ")
    else:
        problem = f"{err.get('msg', 'invalid')}, got {_short(value)}"
    return ConfigError(path, key or None, problem)


def _choices(expected: str) -> str:
    """pydantic's ``"'all', 'sequential' or 'random'"`` as ``all, sequential, random``."""
    return ", ".join(p.strip().strip("'") for p in expected.replace(" or ", ", ").split(","))


def _dotted(loc: tuple[Any, ...]) -> str:
    """``('a', 'b', 0, 'c')`` as ``a.b[0].c``; a key that is empty or holds a dot or a space is quoted."""
    out = ""
    for part in loc:
        if _is_union_tag(part):
            continue
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            text = str(part)
            out += ("." if out else "") + (repr(text) if not text or any(c in text for c in ". ") else text)
    return out


def _is_union_tag(part: Any) -> bool:
    """pydantic puts the chosen member of a tagged or plain union into ``loc`` (e.g. ``'two_finger'``,
    ``'list[float]'``, ``'function-after[...]'``): not a key of the file."""
    text = str(part)
    return isinstance(part, str) and ("[" in text or text in _UNION_TAGS)


_UNION_TAGS = {"two_finger", "suction", "float", "int", "str", "list", "tuple"}


def _known_keys(model: type[BaseModel], loc: list[Any]) -> list[str]:
    """The field names (YAML keys) of the model found by following ``loc`` through ``model``'s annotations
    (fields of models, values of mappings, items of lists and tuples)."""
    current: list[Any] = [model]
    for part in loc:
        if _is_union_tag(part):  # a tagged union's member: keep the model whose ``kind`` is the tag
            tagged = [m for m in _models(current) if _kind_of(m) == part]
            current = tagged or current
            continue
        current = [t for c in current for t in _step(c, part)]
        if not current:
            return []
    models = _models(current)
    if len(models) > 1:
        models = [m for m in models if _kind_of(m) is None] or models[:1]
    return [f.alias or name for name, f in models[0].model_fields.items()] if models else []


def _members(tp: Any) -> list[Any]:
    """``tp`` without ``Annotated`` metadata, a union split into its members."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _members(typing.get_args(tp)[0])
    if origin is typing.Union or origin is types.UnionType:
        return [m for arg in typing.get_args(tp) for m in _members(arg)]
    return [tp]


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _step(tp: Any, part: Any) -> list[Any]:
    """The types that ``part`` of a ``loc`` leads to from a value of type ``tp``."""
    out: list[Any] = []
    for m in _members(tp):
        origin, args = typing.get_origin(m), typing.get_args(m)
        if _is_model(m):
            field = m.model_fields.get(str(part)) if isinstance(part, str) else None
            out += [field.annotation] if field is not None else []
        elif origin in (dict, collections.abc.Mapping) and len(args) == 2:
            out.append(args[1])
        elif origin in (list, tuple, collections.abc.Sequence) and isinstance(part, int):
            out += [a for a in args if a is not Ellipsis]
    return out


def _models(tps: list[Any]) -> list[Any]:
    return [m for tp in tps for m in _members(tp) if _is_model(m)]


def _kind_of(model: Any) -> Any:
    field = model.model_fields.get("kind") if isinstance(model, type) and issubclass(model, BaseModel) else None
    return field.default if field is not None else None


def _short(value: Any, width: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= width else text[: width - 3] + "..."


__all__ = ["FileModel", "KeyProblem", "config_error", "load_model"]
