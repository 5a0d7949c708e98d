"""Validation of tracker parameters: frozen dataclasses whose fields declare their ranges.

A field's metadata ``range=(lo, hi)`` (inclusive) or ``choices=(...)`` is checked by
:func:`check` from ``__post_init__``; the error names the parameter, the allowed range and the
value given, as norfair's constructors do.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np


def rng_field(lo: float, hi: float, default: Any, doc: str = "") -> Any:
    return dataclasses.field(default=default, metadata={"range": (lo, hi), "doc": doc})


def choice_field(default: str, *choices: str) -> Any:
    return dataclasses.field(default=default, metadata={"choices": (default, *choices)})


def shown(value: Any) -> str:
    """``value`` as a message shows it: a number as the number (``3.5``, never
    ``np.float64(3.5)``), an array or sequence as a list of them, anything else as its repr."""
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    if isinstance(value, list | tuple):
        return repr([v.item() if isinstance(v, np.generic) else v for v in value])
    return repr(value.item() if isinstance(value, np.generic) else value)


def _is_int_field(f: dataclasses.Field) -> bool:
    return f.type in (int, "int")


def check(params: Any) -> None:
    """Raise ``ValueError`` for the first field of ``params`` outside its declared range.

    Fields declared ``int`` take whole numbers only (``n_nby=5.5`` is an error, not a crash in
    ``update``); every field is checked before any check across fields, so an error names the
    parameter that is wrong.
    """
    name = type(params).__name__
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        if "range" in f.metadata:
            lo, hi = f.metadata["range"]
            number = isinstance(value, int | float | np.integer | np.floating) \
                and not isinstance(value, bool | np.bool_)
            if _is_int_field(f) and not (isinstance(value, int | np.integer)
                                         and not isinstance(value, bool)):
                raise ValueError(f"{name}.{f.name} must be a whole number in [{lo}, {hi}], "
                                 f"got {shown(value)}")
            if not (number and math.isfinite(value) and lo <= value <= hi):
                raise ValueError(f"{name}.{f.name} must be in [{lo}, {hi}], got {shown(value)}")
        if "choices" in f.metadata and value not in f.metadata["choices"]:
            raise ValueError(f"{name}.{f.name} must be one of "
                             f"{', '.join(f.metadata['choices'])}; got {shown(value)}")


def check_at_most(params: Any, name: str, limit: str) -> None:
    """``ValueError`` unless field ``name`` of ``params`` is <= its field ``limit``."""
    value, bound = getattr(params, name), getattr(params, limit)
    if value > bound:
        raise ValueError(f"{type(params).__name__}.{name} must be <= {limit} "
                         f"({shown(bound)}), got {shown(value)}")


def build(cls: type, params: dict[str, Any]) -> Any:
    """``cls(**params)`` with unknown names reported as a ``ValueError`` listing the known ones."""
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(params) - known)
    if unknown:
        raise ValueError(f"{cls.__name__} has no parameter {unknown[0]!r}; "
                         f"parameters: {', '.join(sorted(known))}")
    return cls(**params)
