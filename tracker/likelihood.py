"""A colour-and-motion likelihood map, and what is read from it: window means and skin blobs.

L = skin x (floor + (1 - floor) x moving), as MSEPF (Shan et al. 2007) fuses its colour cue with
frame differencing: skin that moves weighs most, still skin (a face) counts ``floor`` of it,
anything else nothing. Pure functions on float32 maps; window sums come from integral images,
so a window's mean costs four look-ups whatever its size.
"""

from __future__ import annotations

import cv2
import numpy as np

from tracker import kernels

#: MSEPF's spread of motion, a 5 x 5 square (its map is the frame: 2 px either way): a moving
#: hand's inside differs from the last frame only near its edges and texture; the dilation
#: spreads that over the hand. The guided flock sets its own in frame px (:func:`spread_kernel`).
MOTION_DILATE = np.ones((5, 5), np.uint8)


def skin_motion(skin: np.ndarray, gray: np.ndarray, prev: np.ndarray, threshold: float,
                floor: float | np.ndarray, spread: np.ndarray = MOTION_DILATE) -> np.ndarray:
    """(h, w) float32 L from a skin map in [0, 1] and two grey crops of the same region;
    ``floor``: a number or an (h, w) map of it; ``spread``: the dilation's structuring element
    (map px)."""
    return weigh(skin, motion_mask(gray, prev, threshold, spread), floor)


def motion_mask(gray: np.ndarray, prev: np.ndarray, threshold: float,
                spread: np.ndarray = MOTION_DILATE) -> np.ndarray:
    """(h, w) float32, 1 where the grey level changed by more than ``threshold`` since
    ``prev``, spread by the dilation ``spread``, else 0."""
    moving = cv2.absdiff(gray, prev) > threshold
    return cv2.dilate(moving.astype(np.uint8), spread).astype(np.float32)


def weigh(skin: np.ndarray, moving: np.ndarray, floor: float | np.ndarray) -> np.ndarray:
    """L = skin x (floor + (1 - floor) x moving): still skin weighs ``floor``."""
    return skin * (floor + (1 - floor) * moving)


def floor_map(shape: tuple[int, int], floor: float, inner: float, region: np.ndarray
              ) -> np.ndarray:
    """(h, w) float32 weights of still skin: ``floor`` everywhere but ``inner`` inside
    ``region`` (x0, y0, x1, y1) [map px, rounded outward, clipped]: a per-pixel ``floor`` for
    :func:`skin_motion`."""
    out = np.full(shape, floor, np.float32)
    h, w = shape
    x0, y0 = np.clip(np.floor(region[:2]), 0, (w, h)).astype(int)
    x1, y1 = np.clip(np.ceil(region[2:]), 0, (w, h)).astype(int)
    out[y0:y1, x0:x1] = inner
    return out


def window_means(integral: np.ndarray, centres: np.ndarray, size: np.ndarray) -> np.ndarray:
    """(P,) mean of the map in the windows of (P, 2) or (2,) ``size`` around (P, 2) ``centres``,
    both in map pixels; ``integral`` is the map's ``cv2.integral`` (float64). Windows are
    clipped to the map; a window wholly outside has mean 0."""
    c = np.asarray(centres, np.float64).reshape(-1, 2)
    half = np.broadcast_to(np.asarray(size, np.float64) / 2, c.shape)
    x0, y0, x1, y1 = window_corners(c, half, integral.shape[1] - 1, integral.shape[0] - 1)
    area = (x1 - x0) * (y1 - y0)
    return np.divide(window_sums(integral, x0, y0, x1, y1), area, out=np.zeros(len(c)),
                     where=area > 0)


def blobs(L: np.ndarray, threshold: float
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Connected regions where L > ``threshold``: (k, 2) centroids, (k,) areas [map px],
    (k,) mean L and (k, 4) bounding boxes (x, y, w, h) of each region (8-connectivity,
    OpenCV's labelling)."""
    mask = (L > threshold).astype(np.uint8)
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if n <= 1:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros((0, 4), np.int64)
    sums = np.bincount(labels.ravel(), weights=L.ravel(), minlength=n)[1:]
    areas = stats[1:, cv2.CC_STAT_AREA].astype(np.float64)
    boxes = stats[1:, :4].astype(np.int64)
    return centroids[1:].astype(np.float64), areas, sums / areas, boxes


def on_edge(boxes: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(k,) bool: the (k, 4) boxes (x, y, w, h) that touch the border of a map of ``shape``
    (h, w). A hand coming back into the frame is cut by its edge; a face is not."""
    b = np.asarray(boxes).reshape(-1, 4)
    h, w = shape
    return (b[:, 0] <= 0) | (b[:, 1] <= 0) | (b[:, 0] + b[:, 2] >= w) | (b[:, 1] + b[:, 3] >= h)


def blob_scores(centres: np.ndarray, areas: np.ndarray, means: np.ndarray, near: np.ndarray,
                area: float, gate: float) -> np.ndarray:
    """(k,) how likely each blob is the lost hand: its mean likelihood, discounted by a Gaussian
    of width ``gate`` around ``near`` (where it was last seen) and by how far its area is from
    the hand's ``area`` (a factor 2 either way costs a factor e^-0.5). Blobs under a quarter or
    over four times the hand's area score 0: specks of noise, a whole lit wall."""
    ratio = np.log(np.maximum(areas, 1e-9) / area)
    size = np.where(np.abs(ratio) <= np.log(4.0), np.exp(-0.5 * (ratio / np.log(2.0)) ** 2), 0.0)
    d2 = ((centres - np.asarray(near, float)) ** 2).sum(axis=1)
    return means * size * np.exp(-d2 / (2 * gate**2))


def window_corners(centres: np.ndarray, half: np.ndarray, w: int, h: int
                   ) -> tuple[np.ndarray, ...]:
    """(x0, y0, x1, y1) int arrays of the windows (P, 2) ``centres`` +/- (P, 2) ``half``,
    rounded and clipped to a w x h map."""
    # rint is round's own kernel, minimum/maximum are clip's: without clip's Python layer,
    # which costs more than the arithmetic on a few hundred windows.
    limit = np.array([w, h], np.float64)
    lo = np.minimum(np.maximum(np.rint(centres - half), 0.0), limit).astype(np.intp)
    hi = np.minimum(np.maximum(np.rint(centres + half), 0.0), limit).astype(np.intp)
    return lo[:, 0], lo[:, 1], hi[:, 0], hi[:, 1]


def window_sums(integral: np.ndarray, x0: np.ndarray, y0: np.ndarray, x1: np.ndarray,
                y1: np.ndarray) -> np.ndarray:
    """Sums over windows [x0, x1) x [y0, y1) of the image whose ``cv2.integral`` is given."""
    return integral[y1, x1] - integral[y0, x1] - integral[y1, x0] + integral[y0, x0]


def moment_integrals(L: np.ndarray) -> np.ndarray:
    """(h+1, w+1, 3) float64 integral images of L, x L and y L (x, y: map px), in one
    ``cv2.integral`` call: a window's mass and first moments by four look-ups each. Channel 0
    is L's own integral, bit for bit."""
    h, w = L.shape
    xx = np.arange(w, dtype=np.float32)[None, :]
    yy = np.arange(h, dtype=np.float32)[:, None]
    return cv2.integral(cv2.merge([L, L * xx, L * yy]), sdepth=cv2.CV_64F)


def mean_shift(L: np.ndarray, centres: np.ndarray, size: np.ndarray, iterations: int
               ) -> tuple[np.ndarray, np.ndarray]:
    """Move (P, 2) window centres toward the centroid of L in (P, 2) windows; O(1) per step.

    Returns the new centres and each window's mean of L after the last step. A caller that has
    L's :func:`moment_integrals` already calls :func:`shift_on`.
    """
    return shift_on(moment_integrals(L), centres, size, iterations)


def shift_on(integrals: np.ndarray, centres: np.ndarray, size: np.ndarray, iterations: int
             ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`mean_shift` on a map known by its :func:`moment_integrals` (h+1, w+1, 3) alone,
    compiled (:mod:`tracker.kernels.mean_shift`)."""
    return kernels.load("mean_shift").shift(integrals, centres, size, iterations)


def window_centroid(L: np.ndarray, centre: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The centroid of L in the window ``size`` (w, h) around (2,) ``centre`` (map px): one
    mean-shift step of a single window, from the window's moments (``centre`` if it holds
    no L)."""
    half = np.asarray(size, np.float64) / 2
    x0, y0, x1, y1 = (int(v[0]) for v in window_corners(
        np.asarray(centre, np.float64)[None], half[None], L.shape[1], L.shape[0]))
    m = cv2.moments(np.ascontiguousarray(L[y0:y1, x0:x1]))
    if m["m00"] <= 0:
        return np.asarray(centre, np.float64).copy()
    # Pixel i covers [i, i + 1): its centre is i + 0.5, as in mean_shift.
    return np.array([x0 + m["m10"] / m["m00"] + 0.5, y0 + m["m01"] / m["m00"] + 0.5])


def map_scale(size: np.ndarray, cells: int) -> int:
    """The step s (>= 1) of a map on every s-th pixel that puts at least ``cells`` map px
    across the shorter side of a box of ``size`` (w, h) [px]."""
    return max(1, int(min(size) // cells))


def spread_kernel(radius_px: float, scale: int) -> np.ndarray:
    """The square structuring element that spreads motion ``radius_px`` frame px either way
    on a map of every ``scale``-th pixel (at least its own pixel)."""
    side = 2 * int(round(radius_px / scale)) + 1
    return np.ones((side, side), np.uint8)


def every(image: np.ndarray, s: int) -> np.ndarray:
    """Every s-th pixel of ``image`` (``image[::s, ::s]`` cut to whole multiples of s), by
    OpenCV's nearest-neighbour resize: several times faster than numpy's strided copy of a
    colour crop."""
    if s == 1:
        return np.ascontiguousarray(image)
    h, w = (image.shape[0] // s) * s, (image.shape[1] // s) * s
    return cv2.resize(image[:h, :w], (w // s, h // s), interpolation=cv2.INTER_NEAREST)


def inset(points: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(k,) distance [px] of (k, 2) ``points`` from the nearest border of a map of ``shape``
    (h, w): a blob coming into the frame moves away from it."""
    p = np.asarray(points, float).reshape(-1, 2)
    h, w = shape
    return np.minimum(np.minimum(p[:, 0], w - p[:, 0]), np.minimum(p[:, 1], h - p[:, 1]))


def edge_window(centre: np.ndarray, size: np.ndarray, shape: tuple[int, int]
                ) -> tuple[np.ndarray, np.ndarray]:
    """The window of ``size`` (w, h) around ``centre`` (x, y) [px], where it reaches past the
    border of a frame of ``shape`` (h, w) replaced along that axis by its half against the
    border: a hand cut by the frame's edge hugs it, while the rest of a window centred on the
    visible skin holds the wrist. Returns the new window's centre and size."""
    c, half = np.asarray(centre, float).copy(), np.asarray(size, float) / 2
    out = 2 * half
    H, W = shape
    for axis, limit in ((0, W), (1, H)):
        if c[axis] - half[axis] < 0:
            c[axis], out[axis] = half[axis] / 2, half[axis]
        elif c[axis] + half[axis] > limit:
            c[axis], out[axis] = limit - half[axis] / 2, half[axis]
    return c, out


def leaving(predicted: np.ndarray, shape: tuple[int, int]) -> bool:
    """Whether the hand is predicted (centre at ``predicted`` (x, y), px) to be outside a frame
    of ``shape`` (h, w): more than half of it beyond the edge, so what the flock holds at the
    edge next is at best its rim, more likely something beside the exit (a skin-coloured
    chair; docs/tuning.md)."""
    x, y = np.asarray(predicted, float)
    h, w = shape
    return not (0.0 <= x < w and 0.0 <= y < h)
