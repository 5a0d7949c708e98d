"""Overlap metrics of the tracking community: IoU against the hand's box, the success plot.

A tracker's answer is its centroid (what the paper's metrics score); the box it is judged by
here is its reported box's size centred on that centroid (:func:`scored_boxes`), so that a
result file of boxes scores as the run that wrote it. IoU follows GOT-10k's toolkit
(``got10k.utils.metrics.rect_iou`` with the frame as bound): each box is first brought into
the frame, its left and top edges clipped to 0 and its width and height to what is left of
the frame; a box without area overlaps nothing. The success curve has OTB's thresholds: the
share of frames whose IoU exceeds each of 21 from 0 to 1, and its area under the curve (AUC) is
the curve's mean. The frames scored, and their pooling over a suite, are GOT-10k's: every
judged frame after the start frame (the start box is the truth's), a frame without an answer
overlapping nothing. (OTB's own toolkit also scores the start frame and frames without the
target, and averages per-sequence curves.)
"""

from __future__ import annotations

import numpy as np

#: OTB's success thresholds (``got10k`` ExperimentOTB: 21 bins from 0 to 1).
SUCCESS_THRESHOLDS = np.linspace(0.0, 1.0, 21)
#: Added to the union as GOT-10k's toolkit does, so that two empty boxes overlap 0, not NaN.
UNION_EPS = float(np.finfo(float).eps)


def scored_boxes(centroids: np.ndarray, boxes: np.ndarray, answers: np.ndarray) -> np.ndarray:
    """(N, 4) x, y, w, h [px]: each answer's box size centred on its centroid; NaN where
    ``answers`` is False (no answer)."""
    c = np.asarray(centroids, float)
    wh = np.asarray(boxes, float)[:, 2:]
    out = np.concatenate([c - wh / 2, wh], axis=1)
    out[~np.asarray(answers, bool)] = np.nan
    return out


def scored_box(centroid, box, lost: bool) -> np.ndarray:
    """(4,) :func:`scored_boxes` of one answer (NaN when lost or without a finite centroid)."""
    c = np.asarray(centroid, float)
    answered = not lost and bool(np.isfinite(c).all())
    return scored_boxes(c[None], np.asarray(box, float)[None], np.array([answered]))[0]


def bounded(boxes: np.ndarray, frame_size: tuple[int, int]) -> np.ndarray:
    """(N, 4) boxes brought into the (width, height) frame as GOT-10k's ``rect_iou`` bounds
    them: x, y clipped to [0, W], [0, H]; w, h to [0, W - x], [0, H - y]."""
    b = np.array(boxes, float, copy=True).reshape(-1, 4)
    w, h = frame_size
    b[:, 0] = np.clip(b[:, 0], 0, w)
    b[:, 1] = np.clip(b[:, 1], 0, h)
    b[:, 2] = np.clip(b[:, 2], 0, w - b[:, 0])
    b[:, 3] = np.clip(b[:, 3], 0, h - b[:, 1])
    return b


def iou(boxes: np.ndarray, truth: np.ndarray, frame_size: tuple[int, int]) -> np.ndarray:
    """(N,) IoU of each box with the true box of its frame, both bounded by the frame; 0 where
    either is missing (NaN) or has no area."""
    a, t = bounded(boxes, frame_size), bounded(truth, frame_size)
    missing = ~(np.isfinite(a).all(axis=1) & np.isfinite(t).all(axis=1))
    a[missing], t[missing] = 0.0, 0.0
    lo = np.maximum(a[:, :2], t[:, :2])
    hi = np.minimum(a[:, :2] + a[:, 2:], t[:, :2] + t[:, 2:])
    inter = np.prod(np.maximum(hi - lo, 0.0), axis=1)
    union = np.prod(a[:, 2:], axis=1) + np.prod(t[:, 2:], axis=1) - inter
    return np.clip(inter / (union + UNION_EPS), 0.0, 1.0)


def success_curve(ious: np.ndarray, thresholds: np.ndarray = SUCCESS_THRESHOLDS) -> np.ndarray:
    """The share of ``ious`` above each threshold (OTB's success plot); zeros without any."""
    v = np.asarray(ious, float)
    if not len(v):
        return np.zeros(len(thresholds))
    return (v[:, None] > np.asarray(thresholds)[None, :]).mean(axis=0)


def success(ious: np.ndarray) -> dict:
    """A run's overlap figures from the IoUs of its scored frames: ``success_curve``,
    ``success_auc`` (the curve's mean), ``mean_iou`` (GOT-10k's average overlap) and
    ``success_frames`` (how many frames: the weight when runs are pooled)."""
    v = np.asarray(ious, float)
    curve = success_curve(v)
    return {"success_curve": [float(x) for x in curve], "success_auc": float(curve.mean()),
            "mean_iou": float(v.mean()) if len(v) else 0.0, "success_frames": int(len(v))}


def pooled(runs) -> dict:
    """The overlap figures of ``runs`` (dicts holding :func:`success`'s keys) over all their
    frames together, as GOT-10k pools a dataset; runs without them are left out."""
    mine = [r for r in runs if "success_frames" in r]
    n = sum(r["success_frames"] for r in mine)
    if not n:
        return success(np.zeros(0))
    curve = sum(np.asarray(r["success_curve"]) * r["success_frames"] for r in mine) / n
    mean = sum(r["mean_iou"] * r["success_frames"] for r in mine) / n
    return {"success_curve": [float(x) for x in curve], "success_auc": float(curve.mean()),
            "mean_iou": float(mean), "success_frames": n}
