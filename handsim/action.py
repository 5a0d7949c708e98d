"""The env's action, checked: the tracker's estimate of the hand centroid, a point in the frame.

A wrong action is the caller's mistake: it raises one line saying what was expected.
"""

from __future__ import annotations

import math

import numpy as np

from handsim.errors import HandsimError


def check_action(action, width: int, height: int) -> np.ndarray:
    """``action`` as a (2,) float64 point inside the ``width`` x ``height`` frame [px]."""
    try:
        point = real_array(action, "action").reshape(-1)
    except HandsimError:
        point = np.array([math.nan])
    if point.shape != (2,) or not np.all(np.isfinite(point)) or \
            not (0 <= point[0] <= width and 0 <= point[1] <= height):
        raise HandsimError(
            f"action must be a point (x, y) with 0 <= x <= {width} and 0 <= y <= {height}"
            f" (the hand centroid estimate in pixels); got {plain(action)!r}"
        )
    return point


def real_array(values, name: str) -> np.ndarray:
    """``values`` as a float64 array if they are real numbers (not strings, complex or bool)."""
    try:
        a = np.asarray(values)
    except (TypeError, ValueError):  # ragged nesting
        a = np.asarray(None)
    if a.dtype.kind not in "iuf":
        raise HandsimError(f"{name} must be real numbers, got {plain(values)!r}")
    return a.astype(np.float64)


def plain(values):
    """``values`` with numpy's numbers as Python's, for a message (``[700.0, 10.0]``)."""
    try:
        return np.asarray(values).tolist()
    except (TypeError, ValueError):  # ragged nesting
        return values
