"""MSEPF's likelihood map and its moment integrals, in one compiled pass over the region.

Replaces, bit for bit, :meth:`tracker.colour.HueSatModel.backproject` (given the region's HSV),
:func:`tracker.likelihood.skin_motion` and :func:`tracker.likelihood.moment_integrals`: a
back-projection, an absolute difference, a threshold, a square dilation, three float32 products,
a merge and a three-channel float64 integral, each a pass over the region and a temporary.
The same float32 operations run in the same order, and the integral accumulates each row in
float64 and adds the row above, as ``cv2.integral`` does.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from tracker.colour import HS_MIN_VAL, HueSatModel


def skin_table(model: HueSatModel) -> np.ndarray:
    """(256 x 256,) float32 skin value in [0, 1] of each (hue, saturation) byte pair, as
    ``model.backproject(...) / 255`` gives it for a pixel of value >= ``HS_MIN_VAL`` (the value
    test stays per pixel)."""
    return (model.table().astype(np.float32) / np.float32(255.0)).ravel()


def moments(hsv: np.ndarray, gray: np.ndarray, prev: np.ndarray, table: np.ndarray,
            threshold: float, floor: float, radius: int) -> np.ndarray:
    """(h+1, w+1, 3) float64 integrals of L, x L and y L over a region.

    ``hsv`` (h, w, 3) uint8 (OpenCV's RGB2HSV of the region), ``gray`` and ``prev`` (h, w)
    uint8 grey crops of this frame and the last, ``table`` from :func:`skin_table`; still skin
    weighs ``floor``; motion is a grey change above ``threshold``, spread by a square of side
    2 ``radius`` + 1.
    """
    # For whole grey levels, d > threshold exactly when d > floor(threshold).
    return _moments(np.ascontiguousarray(hsv), np.ascontiguousarray(gray),
                    np.ascontiguousarray(prev), table, np.int32(HS_MIN_VAL),
                    np.int32(math.floor(threshold)), np.float32(floor),
                    np.float32(1.0 - floor), int(radius))


@numba.njit(cache=True, nogil=True, boundscheck=False)
def _moments(hsv, gray, prev, table, min_val, threshold, floor, rest, radius):  # pragma: no cover
    h, w = gray.shape
    moving = _spread_rows(gray, prev, threshold, radius)
    flat = hsv.reshape(h, w * 3)
    # L = skin x (floor + (1 - floor) x moving): moving is 0 or 1, so two factors.
    still = floor + rest * np.float32(0.0)
    moves = floor + rest * np.float32(1.0)
    out = np.zeros((h + 1, (w + 1) * 3), np.float64)
    col = np.empty(w, np.uint8)
    row = np.empty(w, np.float32)
    for y in range(h):
        y0 = max(y - radius, 0)
        y1 = min(y + radius + 1, h)
        col[:] = moving[y0]
        for k in range(y0 + 1, y1):
            spread = moving[k]
            for x in range(w):
                col[x] |= spread[x]
        px = flat[y]
        for x in range(w):
            j = 3 * x
            skin = table[np.intp(px[j]) * 256 + np.intp(px[j + 1])]
            if px[j + 2] < min_val:
                skin = np.float32(0.0)
            row[x] = skin * (moves if col[x] else still)
        above, here = out[y], out[y + 1]
        s0 = s1 = s2 = 0.0
        fy = np.float32(y)
        for x in range(w):  # as cv2.integral: a row's running sum in float64, plus the row above
            v = row[x]
            s0 += v
            s1 += v * np.float32(x)
            s2 += v * fy
            j = 3 * (x + 1)
            here[j] = above[j] + s0
            here[j + 1] = above[j + 1] + s1
            here[j + 2] = above[j + 2] + s2
    return out.reshape(h + 1, w + 1, 3)


@numba.njit(cache=True, nogil=True, boundscheck=False)
def _spread_rows(gray, prev, threshold, radius):  # pragma: no cover
    """(h, w) uint8: 1 where the grey level changed by more than ``threshold``, dilated along
    each row by ``radius`` (the columns are spread as L is made)."""
    h, w = gray.shape
    pad = np.zeros(w + 2 * radius, np.uint8)
    out = np.empty((h, w), np.uint8)
    for y in range(h):
        g, p, r = gray[y], prev[y], out[y]
        for x in range(w):
            d = np.int32(g[x]) - np.int32(p[x])
            pad[x + radius] = (d > threshold) | (-d > threshold)
        r[:] = pad[:w]
        for k in range(1, 2 * radius + 1):  # one vectorised pass per offset
            for x in range(w):
                r[x] |= pad[x + k]
    return out
