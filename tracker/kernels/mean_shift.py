"""Mean shift of many windows on a map known by its moment integrals, in one compiled loop.

Replaces, bit for bit, the numpy steps it was written as (each a pass over all windows, a
temporary and a Python call: corners rounded and clipped, four look-ups per sum, the centroid
taken where a window holds mass), about fifteen calls an iteration: on a hundred windows their
cost is the calls, not the arithmetic. The same float64 operations run in the same order.
"""

from __future__ import annotations

import numba
import numpy as np

#: A window holding less mass than this keeps its centre.
MIN_MASS = 1e-9


def shift(integrals: np.ndarray, centres: np.ndarray, size: np.ndarray, iterations: int
          ) -> tuple[np.ndarray, np.ndarray]:
    """(P, 2) centres after ``iterations`` mean-shift steps of windows of (P, 2) or (2,)
    ``size`` from (P, 2) ``centres`` (map px), and each window's mean of the map after the
    last step; ``integrals`` (h+1, w+1, 3) float64 of L, x L and y L
    (:func:`tracker.likelihood.moment_integrals`)."""
    c = np.array(centres, np.float64).reshape(-1, 2)
    half = np.ascontiguousarray(np.broadcast_to(np.asarray(size, np.float64) / 2.0, c.shape))
    rho = _shift(np.ascontiguousarray(integrals), c, half, int(iterations))
    return c, rho


@numba.njit(cache=True, nogil=True, inline="always")
def _corner(v, limit):  # pragma: no cover
    """A window's edge rounded (half to even) and clipped to [0, limit], as an index."""
    return np.intp(min(max(np.rint(v), 0.0), limit))


@numba.njit(cache=True, nogil=True, inline="always")
def _sum(s, k, x0, y0, x1, y1):  # pragma: no cover
    return s[y1, x1, k] - s[y0, x1, k] - s[y1, x0, k] + s[y0, x0, k]


@numba.njit(cache=True, nogil=True, boundscheck=False)
def _shift(s, c, half, iterations):  # pragma: no cover
    """Moves ``c`` in place; returns each window's mean after the last step."""
    w = np.float64(s.shape[1] - 1)
    h = np.float64(s.shape[0] - 1)
    n = c.shape[0]
    for _ in range(iterations):
        for i in range(n):
            x0, x1 = _corner(c[i, 0] - half[i, 0], w), _corner(c[i, 0] + half[i, 0], w)
            y0, y1 = _corner(c[i, 1] - half[i, 1], h), _corner(c[i, 1] + half[i, 1], h)
            mass = _sum(s, 0, x0, y0, x1, y1)
            if mass > MIN_MASS:
                c[i, 0] = _sum(s, 1, x0, y0, x1, y1) / mass + 0.5
                c[i, 1] = _sum(s, 2, x0, y0, x1, y1) / mass + 0.5
    rho = np.empty(n, np.float64)
    for i in range(n):
        x0, x1 = _corner(c[i, 0] - half[i, 0], w), _corner(c[i, 0] + half[i, 0], w)
        y0, y1 = _corner(c[i, 1] - half[i, 1], h), _corner(c[i, 1] + half[i, 1], h)
        rho[i] = _sum(s, 0, x0, y0, x1, y1) / max((x1 - x0) * (y1 - y0), 1)
    return rho
