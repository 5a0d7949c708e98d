"""Plane geometry of the arm: unit vectors of directions, and the annulus a two-link arm's
wrist can reach about its pivot."""

from __future__ import annotations

import numpy as np


def unit(angles: np.ndarray) -> np.ndarray:
    """(n, 2) unit vectors of (n,) directions [rad]."""
    return np.stack([np.cos(angles), np.sin(angles)], 1)


def within_reach(points: np.ndarray, pivot: np.ndarray, near: float, far: float) -> np.ndarray:
    """Points moved radially into the annulus near <= |p - pivot| <= far a two-link arm reaches."""
    d = points - pivot
    r = np.maximum(np.hypot(d[:, 0], d[:, 1])[:, None], 1e-9)
    return pivot + d * (np.clip(r, near, far) / r)


def clear_of_pivot(points: np.ndarray, pivot: np.ndarray, near: float) -> np.ndarray:
    """(n, 2) points [m] in a right arm's frame, those closer than ``near`` to the ``pivot``
    moved toward the body's centre (+x) onto that circle: a hand resting close to its own
    armpit lies across the body, where pushing it straight out from the pivot would swing it
    to any side (down, below the frame)."""
    d = points - pivot
    inside = np.hypot(d[:, 0], d[:, 1]) < near
    out = np.array(points, dtype=np.float64)
    dy = np.clip(d[inside, 1], -near, near)
    out[inside, 0] = pivot[0] + np.sqrt(near * near - dy * dy)
    return out
