"""JSON that every parser reads: no ``NaN`` or ``Infinity``, ``null`` where a number does not exist.

Python's :mod:`json` writes a non-finite float as ``NaN`` or ``Infinity``, which JSON does not
have (RFC 8259) and strict parsers reject. Every JSON file and line handtrack writes goes through
:func:`dumps`: a non-finite number (a metric that does not exist for a run) becomes ``null``,
NumPy scalars and arrays become plain numbers and lists, and anything left that is not JSON
raises instead of being written.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def finite(value: Any) -> Any:
    """``value`` with every non-finite float replaced by None, NumPy values as Python ones
    (mappings, lists and tuples walked; other values returned as they are)."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value


def dumps(value: Any, **kwargs: Any) -> str:
    """``json.dumps`` of :func:`finite` ``(value)``, refusing NaN and Infinity
    (``allow_nan=False``); ``kwargs`` as for :func:`json.dumps` (``indent``)."""
    return json.dumps(finite(value), allow_nan=False, **kwargs)
