"""Scoring a tracker against ground truth, the way the paper's Table 2 was scored by eye.

Pure functions on per-frame arrays. The tracker starts from the true box at the first frame
where the hand is fully visible (the paper leaves detection out of its lengths). A frame is
*judged* when the truth sees the hand in it; frames without the target (the hand out of view, a
blank row in a real clip's truth) are not judged and never count as losses. The run ends at the
first judged frame where the tracker's centroid is off the hand mask (wrist and arm skin are not
hand) or it has declared itself lost; its tracking length is the judged frames before that. The
start frame counts: a tracker off the hand at its first judged update has tracked 1 frame.

A judged frame without an answer (the tracker lost, or a non-finite centroid) is a miss in
every metric: off the hand, outside every precision threshold, and its centre error is the
frame's diagonal (:func:`miss_error`: as far as an answer inside the frame can be from the
hand), so the mean centre error stays finite and a tracker that answers nothing scores worst.
A failed run (a user's tracker that raised or broke the protocol) counts as having answered
nothing at all: tracked 0, on the hand 0, precision 0 at every threshold, centre error the
diagonal.

Where the sequence has the user's other hand and the hands cross
(:mod:`~handsim.eval.scoring.crossings`), a run also says how many crossings were judged
(``crossings``), how many the tracker met on the target (``crossings_met``) and how many of
those it held (``crossings_held``); a failed run met them all and held none. A sequence without
a crossing adds none of these keys.

Beside the paper's figures, the tracking community's: the success plot's AUC and the average
overlap with the hand's box (:mod:`~handsim.eval.scoring.overlap`), and VOT's reset protocol,
failures per 100 frames and accuracy (:mod:`~handsim.eval.scoring.resets`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from handsim.eval.scoring import crossings, overlap, resets
from handsim.world.camera import FRAME_H, FRAME_W

#: The visible fraction of a hand seen whole: a tracker starts on the first such frame.
FULLY_VISIBLE = 1.0
#: OTB's precision threshold [px], and the thresholds of the stored precision curve.
PRECISION_PX = 20.0
CURVE_PX = np.arange(0, 51, 2.0)
#: Loss causes: the hand moving faster than this [px/frame] is quick motion; a posture change
#: or a lighting change of more than LIGHT_CHANGE within CAUSE_WINDOW frames before the loss.
QUICK_PX_PER_FRAME = 15.0
CAUSE_WINDOW = 15
LIGHT_CHANGE, LIGHT_BLOCK = 0.05, 6
#: The metrics of a run that depend on the on-target criterion (the rest, centre error and
#: precision, do not).
CRITERION_KEYS = ("tracked_frames", "judged_frames", "on_hand_fraction", "lost_at",
                  "lost_cause")
#: The crossing counts of a run (they depend on the criterion too), where its sequence has any.
CROSSING_KEYS = ("crossings", "crossings_met", "crossings_held")


def fully_visible(visible) -> np.ndarray | bool:
    """Whether the hand is whole in the frame (a visible fraction of 1): where a tracker is
    started, or started again by VOT's protocol."""
    return np.asarray(visible) >= FULLY_VISIBLE


def start_frame(visible: np.ndarray) -> int | None:
    """First frame where the hand is fully visible, or None."""
    full = np.flatnonzero(fully_visible(visible))
    return int(full[0]) if len(full) else None


def judged_frames(visible: np.ndarray, truth_centroids: np.ndarray) -> np.ndarray:
    """(N,) bool: frames whose truth sees the target (some of it visible, a finite centroid)."""
    c = np.asarray(truth_centroids, float)
    return (np.nan_to_num(np.asarray(visible, float)) > 0) & np.isfinite(c).all(axis=1)


def first_loss(on_target: np.ndarray, judged: np.ndarray, start: int) -> int | None:
    """The first judged frame after ``start`` where ``on_target`` is False, or None."""
    miss = ~np.asarray(on_target, bool) & np.asarray(judged, bool)
    after = np.flatnonzero(miss[start + 1:])
    return int(after[0]) + start + 1 if len(after) else None


def tracking_length(on_target: np.ndarray, start: int, judged: np.ndarray | None = None) -> int:
    """Judged frames from ``start`` until the first judged miss (the start frame included).

    ``on_target[k]`` says the tracker's output at frame k is on the hand (and not lost); the
    start frame itself is on target by construction (the tracker starts from the true box).
    Without ``judged`` every frame is judged.
    """
    judged = np.ones(len(on_target), bool) if judged is None else np.asarray(judged, bool)
    judged = judged.copy()
    judged[start] = True
    end = first_loss(on_target, judged, start)
    return int(np.count_nonzero(judged[start:end]))


def miss_error(frame_size: tuple[int, int]) -> float:
    """The centre error [px] of a judged frame without an answer: the diagonal of the
    (width, height) frame."""
    return float(np.hypot(*frame_size))


def answered(centroids: np.ndarray, lost: np.ndarray) -> np.ndarray:
    """(N,) bool: frames with an answer (not declared lost, a finite centroid)."""
    return ~np.asarray(lost, bool) & np.isfinite(np.asarray(centroids, float)).all(axis=1)


def centre_errors(centroids: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """(N,) distance [px] from each output centroid to the true hand centroid (NaN if unseen)."""
    d = np.asarray(centroids, float) - np.asarray(truth, float)
    return np.hypot(d[:, 0], d[:, 1])


def judged_errors(centroids: np.ndarray, truth: np.ndarray, answers: np.ndarray,
                  judged: np.ndarray, frame_size: tuple[int, int]) -> np.ndarray:
    """(N,) centre error [px] of each judged frame: the distance for an answer,
    :func:`miss_error` for a frame without one; NaN for a frame that is not judged."""
    e = np.where(answers, centre_errors(centroids, truth), miss_error(frame_size))
    return np.where(judged, e, np.nan)


def precision(errors: np.ndarray, threshold: float = PRECISION_PX) -> float:
    """OTB precision: the share of judged frames whose error is within threshold (NaN marks a
    frame that is not judged; an infinite error is a miss)."""
    return float(precision_curve(errors, np.array([threshold]))[0])


def precision_curve(errors: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """:func:`precision` at each of ``thresholds`` [px] (0 everywhere without judged frames)."""
    e = np.asarray(errors, float)
    e = e[~np.isnan(e)]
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
              seconds: float, frame_size: tuple[int, int] = (FRAME_W, FRAME_H),
              failed_at: int | None = None, hand_boxes: np.ndarray | None = None,
              other_boxes: np.ndarray | None = None, answer_boxes: np.ndarray | None = None,
              reset: tuple[np.ndarray, np.ndarray] | None = None) -> dict:
    """All per-run metrics of one tracker on one sequence (arrays indexed by frame).

    Rates (on-hand fraction, precision, centre error) are over the judged frames from the
    start; a frame without an answer is a miss in each (its error :func:`miss_error` of the
    (width, height) ``frame_size`` [px]). A run that failed at frame ``failed_at`` answered
    nothing: it scores 0 in every metric, its centre error the miss error, and it is lost
    there (cause ``failed``). ``hand_boxes`` and ``other_boxes`` (N, 4) are the target's and
    the other hand's (x, y, w, h) boxes, zeros where not seen: with them, the crossing counts
    (:func:`crossing_counts`) where the hands cross. With ``hand_boxes`` and the tracker's
    ``answer_boxes`` (N, 4), the overlap figures (:func:`overlap_figures`); with ``reset``
    (codes, boxes of VOT's protocol, :mod:`~handsim.eval.scoring.resets`), its figures.
    """
    judged = judged_frames(visible, truth_centroids)
    judged[start] = True
    answers = answered(centroids, lost)
    if failed_at is not None:
        answers[:] = False
    on_target = np.asarray(on_hand, bool) & answers
    on_target[start] = failed_at is None  # the start box is the truth's
    length = tracking_length(on_target, start, judged) if failed_at is None else 0
    lost_at = first_loss(on_target, judged, start) if failed_at is None else failed_at
    n = len(on_hand)
    errors = judged_errors(centroids, truth_centroids, answers, judged, frame_size)[start:]
    updates = max(n - start - 1, 1)
    run = {
        "frames": n,
        "start": start,
        "tracked_frames": length,
        "judged_frames": int(np.count_nonzero(judged[start:])),
        "on_hand_fraction": round(float(np.mean(on_target[start:][judged[start:]])), 6),
        "precision_20px": round(precision(errors), 6),
        "precision_curve": [round(float(v), 4) for v in precision_curve(errors, CURVE_PX)],
        "mean_center_error_px": round(float(np.nanmean(errors)), 3),
        "ms_per_frame": round(seconds / updates * 1e3, 3),
        "lost_at": lost_at,
        "lost_cause": "failed" if failed_at is not None else None if lost_at is None else
        loss_cause(lost_at, visible, over_face, speed, posture, light),
    }
    if hand_boxes is not None and other_boxes is not None:
        run.update(crossing_counts(hand_boxes, other_boxes, on_target,
                                   None if failed_at is None else start))
    if hand_boxes is not None and answer_boxes is not None:
        run.update(overlap_figures(centroids, answer_boxes, answers, hand_boxes, judged, start,
                                   frame_size))
    if hand_boxes is not None and reset is not None:
        run.update(resets.figures(*reset, hand_boxes, judged, frame_size))
    return run


def overlap_figures(centroids: np.ndarray, answer_boxes: np.ndarray, answers: np.ndarray,
                    hand_boxes: np.ndarray, judged: np.ndarray, start: int,
                    frame_size: tuple[int, int]) -> dict:
    """:func:`overlap.success` of a run: the IoU of its scored boxes with the hand's box on
    the judged frames after ``start`` (a frame without an answer overlaps nothing)."""
    scored = overlap.scored_boxes(centroids, answer_boxes, answers)
    frames = np.asarray(judged, bool).copy()
    frames[:start + 1] = False
    return overlap.success(overlap.iou(scored[frames], np.asarray(hand_boxes, float)[frames],
                                       frame_size))


def crossing_counts(hand_boxes: np.ndarray, other_boxes: np.ndarray, on_target: np.ndarray,
                    failed_from: int | None = None) -> dict:
    """:data:`CROSSING_KEYS` of a run (on the target where ``on_target``), or {} when the hands
    never cross. A run that failed, started at frame ``failed_from``, met every judged crossing
    from there and held none."""
    if failed_from is not None:
        on_target = np.arange(len(on_target)) >= failed_from
    found = crossings.crossings(hand_boxes, other_boxes, on_target)
    if not found:
        return {}
    s = crossings.summary(found)
    held = 0 if failed_from is not None else s["held"]
    return dict(zip(CROSSING_KEYS, (s["crossings"], s["met"], held), strict=True))
