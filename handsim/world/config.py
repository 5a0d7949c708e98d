"""Frozen-dataclass configuration built from TOML tables, with strict validation.

A field declares its allowed values in its metadata (``bounded(lo, hi)`` or ``one_of(...)``);
:func:`build` turns a mapping into the dataclass, rejecting unknown keys and out-of-range values
with a message naming the file, the key and the allowed range.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import types
import typing
from collections.abc import Mapping
from typing import Any

from handsim.errors import ScenarioError


def bounded(lo: float, hi: float, **kw: Any) -> dict[str, Any]:
    """Field metadata: numeric value (or every element of a tuple) within [lo, hi].

    ``ordered=True`` on a ``(low, high)`` pair also requires low <= high.
    """
    return {"range": (lo, hi), **kw}


def one_of(*choices: str) -> dict[str, Any]:
    """Field metadata: a string from a fixed set."""
    return {"choices": tuple(choices)}


def build(
    cls: type, data: Mapping[str, Any], where: str, prefix: str = "", **given: Any
) -> Any:
    """Build dataclass ``cls`` from ``data``; ``where`` (a file name) and ``prefix`` label errors.

    ``given`` supplies fields already converted by the caller (such as a resolved reference).
    """
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{where}: '{prefix.rstrip('.') or 'root'}' must be a table")
    known = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - set(known))
    if unknown:
        raise ScenarioError(
            f"{where}: unknown key '{prefix}{unknown[0]}'; allowed keys: {', '.join(sorted(known))}"
        )
    hints = typing.get_type_hints(cls)
    kwargs = dict(given)
    for name, f in known.items():
        if name in given:
            continue
        if name not in data:
            missing = dataclasses.MISSING
            if f.default is missing and f.default_factory is missing:
                raise ScenarioError(f"{where}: missing required key '{prefix}{name}'")
            continue
        kwargs[name] = _convert(hints[name], data[name], f.metadata, where, prefix + name)
    try:
        return cls(**kwargs)
    except ScenarioError as exc:  # a check across fields, in __post_init__: name the file
        if str(exc).startswith(where):
            raise
        raise ScenarioError(f"{where}: {exc}") from None


def check_fields(obj: Any) -> None:
    """Validate a config dataclass made in Python (not read from TOML) as :func:`build` would:
    types, ranges and choices of its own fields (nested dataclasses check themselves)."""
    hints = typing.get_type_hints(type(obj))
    for f in dataclasses.fields(obj):
        if f.init and not dataclasses.is_dataclass(hints[f.name]) \
                and not dataclasses.is_dataclass(getattr(obj, f.name)):  # an optional table
            _convert(hints[f.name], getattr(obj, f.name), f.metadata, type(obj).__name__, f.name)


def _convert(tp: Any, value: Any, meta: Mapping[str, Any], where: str, key: str) -> Any:
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, where, key + ".")
    if origin in (typing.Union, types.UnionType):
        options = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None or (isinstance(value, str) and value == "none"):
            return None
        return _convert(options[0], value, meta, where, key)
    if origin is tuple:
        args = typing.get_args(tp)
        if not isinstance(value, list | tuple):
            raise ScenarioError(f"{where}: '{key}' must be a list, got {value!r}")
        n = len(args) if args[-1] is not Ellipsis else len(value)
        if len(value) != n:
            raise ScenarioError(f"{where}: '{key}' must have {n} elements, got {len(value)}")
        elem = args[0] if args[-1] is Ellipsis else None
        out = tuple(
            _convert(elem or args[i], v, meta, where, f"{key}[{i}]") for i, v in enumerate(value)
        )
        if meta.get("ordered") and list(out) != sorted(out):
            raise ScenarioError(f"{where}: '{key}' is a range [low, high] and needs low <= high, "
                                f"got {list(value)}")
        return out
    return _scalar(tp, value, meta, where, key)


def _scalar(tp: Any, value: Any, meta: Mapping[str, Any], where: str, key: str) -> Any:
    if tp is bool:
        if not isinstance(value, bool):
            raise ScenarioError(f"{where}: '{key}' must be true or false, got {value!r}")
        return value
    if tp in (int, float):
        ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
        if not ok or (tp is int and not float(value).is_integer()) or not math.isfinite(value):
            kind = "an integer" if tp is int else "a number"
            raise ScenarioError(f"{where}: '{key}' must be {kind}, got {value!r}")
        value = tp(value)
        lo, hi = meta.get("range", (-math.inf, math.inf))
        if not lo <= value <= hi:
            raise ScenarioError(f"{where}: '{key}' must be in [{lo}, {hi}], got {value}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ScenarioError(f"{where}: '{key}' must be a string, got {value!r}")
        choices = meta.get("choices")
        if choices and value not in choices:
            raise ScenarioError(
                f"{where}: '{key}' must be one of {', '.join(choices)}; got {value!r}"
            )
        return value
    raise TypeError(f"unsupported config type {tp!r} for {key}")  # a programming error
