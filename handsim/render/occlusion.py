"""Two hands in depth order: what the layer in front hides of the one behind.

Each arm and hand is drawn into its own label canvas (:class:`~handsim.render.arm.LayerTruth`).
Where the front layer has anything (hand, arm skin or sleeve), the back layer's labels and hand
parts are cleared, so its truth (mask, box, keypoint visibility) is only what the frame shows of
it; the hand pixels cleared are counted (``hidden``), so its visible fraction falls as it goes
behind the other hand, as it does when it leaves the frame.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from handsim.render.arm import LayerTruth
from handsim.render.labels import HAND


def _overlap(a: LayerTruth, b: LayerTruth) -> tuple[slice, slice, slice, slice] | None:
    """(rows, cols) of ``a``'s canvas and of ``b``'s over the frame box both cover."""
    (ax, ay), (bx, by) = a.origin, b.origin
    ah, aw = a.label.shape
    bh, bw = b.label.shape
    x0, y0 = max(ax, bx), max(ay, by)
    x1, y1 = min(ax + aw, bx + bw), min(ay + ah, by + bh)
    if x1 <= x0 or y1 <= y0:
        return None
    return (slice(y0 - ay, y1 - ay), slice(x0 - ax, x1 - ax),
            slice(y0 - by, y1 - by), slice(x0 - bx, x1 - bx))


def occlude(back: LayerTruth, front: LayerTruth) -> LayerTruth:
    """``back`` as seen behind ``front``: labels and parts cleared under ``front``'s layer."""
    box = _overlap(back, front)
    if box is None:
        return back
    ar, ac, br, bc = box
    cover = front.label[br, bc] > 0
    if not cover.any():
        return back
    label, parts = back.label.copy(), back.parts.copy()
    hidden = int(np.count_nonzero(cover & (label[ar, ac] == HAND)))
    label[ar, ac][cover] = 0
    parts[ar, ac][cover] = 0
    return dataclasses.replace(back, label=label, parts=parts, hidden=back.hidden + hidden)


def merged_cover(covers: list) -> tuple[tuple[int, int], np.ndarray] | None:
    """One cover ((x, y), alpha) for layers composited back to front, each ((x, y), alpha):
    what they cover together (alpha over alpha), so effects that apply to the layers only
    (a plate's noise and compression) apply once where they overlap."""
    if len(covers) <= 1:
        return covers[0] if covers else None
    x0 = min(x for (x, _), _ in covers)
    y0 = min(y for (_, y), _ in covers)
    x1 = max(x + a.shape[1] for (x, _), a in covers)
    y1 = max(y + a.shape[0] for (_, y), a in covers)
    out = np.zeros((y1 - y0, x1 - x0), np.float32)
    for (x, y), alpha in covers:
        a = alpha.astype(np.float32) / 255.0
        region = out[y - y0:y - y0 + a.shape[0], x - x0:x - x0 + a.shape[1]]
        region[:] = a + region * (1.0 - a)
    return (x0, y0), np.rint(out * 255.0).astype(np.uint8)
