"""Scoring a tracker against ground truth, the way the paper's Table 2 was scored by eye.

Pure functions on per-frame arrays. The tracker starts from the true box at the first frame
where the hand is fully visible (the paper leaves detection out of its lengths); its tracking
length is the number of frames from that start until its centroid first leaves the hand mask
(wrist and arm skin are not hand) or it declares itself lost. The start frame counts: a tracker
that is off the hand at the first update has tracked 1 frame.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: OTB's precision threshold [px], and the thresholds of the stored precision curve.
PRECISION_PX = 20.0
CURVE_PX = np.arange(0, 51, 2.0)
#: Loss causes: the hand moving faster than this [px/frame] is quick motion; a posture change
#: or a lighting change of more than LIGHT_CHANGE within CAUSE_WINDOW frames before the loss.
QUICK_PX_PER_FRAME = 15.0
CAUSE_WINDOW = 15
LIGHT_CHANGE, LIGHT_BLOCK = 0.05, 6


def start_frame(visible: np.ndarray) -> int | None:
    """First frame where the hand is fully visible, or None."""
    full = np.flatnonzero(np.asarray(visible) >= 1.0)
    return int(full[0]) if len(full) else None


def tracking_length(on_target: np.ndarray, start: int) -> int:
    """Frames from ``start`` until ``on_target`` is first False (the start frame included).

    ``on_target[k]`` says the tracker's output at frame k is on the hand (and not lost); the
    start frame itself is on target by construction (the tracker starts from the true box).
    """
    after = np.asarray(on_target[start + 1:], bool)
    misses = np.flatnonzero(~after)
    return int(misses[0]) + 1 if len(misses) else len(after) + 1


def centre_errors(centroids: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """(N,) distance [px] from each output centroid to the true hand centroid (NaN if unseen)."""
    d = np.asarray(centroids, float) - np.asarray(truth, float)
    return np.hypot(d[:, 0], d[:, 1])


def precision(errors: np.ndarray, threshold: float = PRECISION_PX) -> float:
    """OTB precision: the share of frames with a visible hand whose error is within threshold."""
    e = np.asarray(errors, float)
    e = e[np.isfinite(e)]
    return float(np.mean(e <= threshold)) if len(e) else 0.0


def precision_curve(errors: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    e = np.asarray(errors, float)
    e = e[np.isfinite(e)]
    if not len(e):
        return np.zeros(len(thresholds))
    return (e[None, :] <= np.asarray(thresholds)[:, None]).mean(axis=1)


def loss_cause(frame: int, visible: np.ndarray, over_face: np.ndarray, speed: np.ndarray,
               posture: Sequence[str], light: np.ndarray) -> str:
    """What was happening when the tracker was lost at ``frame``: causes joined by '+'."""
    lo = max(frame - CAUSE_WINDOW, 0)
    causes = []
    if visible[frame] < 1.0:
        causes.append("hand_leaving_view")
    if over_face[frame]:
        causes.append("over_face")
    if np.max(speed[lo:frame + 1]) > QUICK_PX_PER_FRAME:
        causes.append("quick_motion")
    if len(set(posture[lo:frame + 1])) > 1:
        causes.append("posture_change")
    # Light before and at the loss, each averaged over LIGHT_BLOCK frames so that flicker
    # (a 10 Hz beat: a period of 3 frames) does not count as a change.
    before = np.mean(light[lo:lo + LIGHT_BLOCK])
    at = np.mean(light[max(frame + 1 - LIGHT_BLOCK, 0):frame + 1])
    if abs(at - before) > LIGHT_CHANGE * max(before, 1e-9):
        causes.append("lighting_change")
    return "+".join(causes) or "other"


def score_run(*, start: int, centroids: np.ndarray, on_hand: np.ndarray, lost: np.ndarray,
              truth_centroids: np.ndarray, visible: np.ndarray, over_face: np.ndarray,
              speed: np.ndarray, posture: Sequence[str], light: np.ndarray,
              seconds: float) -> dict:
    """All per-run metrics of one tracker on one sequence (arrays indexed by frame)."""
    on_target = np.asarray(on_hand, bool) & ~np.asarray(lost, bool)
    length = tracking_length(on_target, start)
    n = len(on_hand)
    errors = centre_errors(centroids, truth_centroids)[start:]
    errors[np.asarray(visible)[start:] <= 0] = np.nan
    lost_at = start + length if start + length < n else None
    updates = max(n - start - 1, 1)
    return {
        "frames": n,
        "start": start,
        "tracked_frames": length,
        "on_hand_fraction": round(float(np.mean(on_target[start:])), 6),
        "precision_20px": round(precision(errors), 6),
        "precision_curve": [round(float(v), 4) for v in precision_curve(errors, CURVE_PX)],
        "mean_center_error_px": round(float(np.nanmean(errors)), 3)
        if np.isfinite(errors).any() else None,
        "ms_per_frame": round(seconds / updates * 1e3, 3),
        "lost_at": lost_at,
        "lost_cause": None if lost_at is None else loss_cause(lost_at, visible, over_face,
                                                               speed, posture, light),
    }
