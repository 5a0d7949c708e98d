"""VOT's reset-based protocol: a tracker re-initialised after each failure, its failures counted.

VOT's supervised ("baseline") experiment, as the ``got10k`` toolkit runs it
(``ExperimentVOT.run_supervised``): a frame where the tracker's box does not overlap the truth
(IoU 0, or no answer) is a failure; the tracker is initialised again on the true box
``SKIP_FRAMES`` frames later; accuracy is the mean IoU of the frames it tracked, without the
``BURN_IN`` frames that follow each initialisation (they overlap well by construction).
Robustness is the failures per 100 judged frames. Here a frame the truth does not judge (the
hand out of sight) is never a failure and never scored, and a re-initialisation waits, beyond
``SKIP_FRAMES``, for a frame where the hand is fully visible, as the bench's start does.

A run under this protocol is a :class:`ResetLog`: per frame a code (VOT's result files: 1 an
initialisation, 2 a failure, 0 a frame skipped after one) or a box. :func:`figures` scores a log
whether it was run here or read from a VOT result file.
"""

from __future__ import annotations

import numpy as np

from handsim.eval.formats.result_files import FAILURE, INIT, SKIPPED, TRACKED
from handsim.eval.scoring import overlap

__all__ = ["FAILURE", "INIT", "SKIPPED", "TRACKED", "ResetLog", "ResetRun", "figures",
           "pooled", "worst"]
#: Frames before the start frame: not part of the run.
BEFORE = -2
SKIP_FRAMES = 5  # [frames] from a failure to the re-initialisation (VOT, got10k: 5)
BURN_IN = 10  # [frames] after an initialisation left out of accuracy (VOT, got10k: 10)
PER_FRAMES = 100  # robustness is failures per this many judged frames


class ResetLog:
    """One tracker's run under VOT's protocol, frame by frame: what it was doing at each."""

    def __init__(self, n: int) -> None:
        self.codes = np.full(n, BEFORE, np.int8)
        self.boxes = np.full((n, 4), np.nan)
        self.wait_until: int | None = None  # set while failed: earliest re-initialisation

    @property
    def failed(self) -> bool:
        return self.wait_until is not None

    def init(self, k: int) -> None:
        """The tracker was (re-)initialised on the true box at frame ``k``."""
        self.codes[k], self.wait_until = INIT, None

    def skip(self, k: int) -> None:
        self.codes[k] = SKIPPED

    def due(self, k: int, fully_visible: bool) -> bool:
        """Whether a failed tracker is initialised again at frame ``k``."""
        return self.failed and k >= self.wait_until and fully_visible

    def track(self, k: int, box: np.ndarray, truth_box: np.ndarray, judged: bool,
              frame_size: tuple[int, int]) -> None:
        """The tracker's scored box at frame ``k`` (NaN: no answer); a judged frame it does
        not overlap is a failure, and it waits ``SKIP_FRAMES`` to start again."""
        self.boxes[k] = box
        hit = overlap.iou(np.asarray(box, float)[None], np.asarray(truth_box, float)[None],
                          frame_size)[0]
        if judged and hit <= 0.0:
            self.codes[k], self.wait_until = FAILURE, k + SKIP_FRAMES
            self.boxes[k] = np.nan
        else:
            self.codes[k] = TRACKED


def figures(codes: np.ndarray, boxes: np.ndarray, truth_boxes: np.ndarray, judged: np.ndarray,
            frame_size: tuple[int, int]) -> dict:
    """A reset run's ``vot_failures``, ``vot_frames`` (judged frames from the start),
    ``vot_failure_rate`` (failures per 100 of them), ``vot_accuracy`` (mean IoU over the
    tracked judged frames outside each burn-in; None without any) and ``vot_accuracy_frames``
    (how many: the weight when runs are pooled)."""
    codes = np.asarray(codes)
    judged = np.asarray(judged, bool) & (codes != BEFORE)
    scored = (codes == TRACKED) & judged
    for k in np.flatnonzero(codes == INIT):
        scored[k:k + BURN_IN] = False
    ious = overlap.iou(boxes[scored], np.asarray(truth_boxes, float)[scored], frame_size)
    failures = int(np.count_nonzero(codes == FAILURE))
    frames = int(np.count_nonzero(judged))
    return {"vot_failures": failures, "vot_frames": frames,
            "vot_failure_rate": PER_FRAMES * failures / frames if frames else 0.0,
            "vot_accuracy": float(ious.mean()) if len(ious) else None,
            "vot_accuracy_frames": int(len(ious))}


def pooled(runs) -> dict:
    """Failures per 100 frames and accuracy over ``runs`` together, their frames pooled as
    VOT pools a dataset's; runs without the figures are left out."""
    mine = [r for r in runs if "vot_failures" in r]
    frames = sum(r["vot_frames"] for r in mine)
    failures = sum(r["vot_failures"] for r in mine)
    acc = [(r["vot_accuracy"], r["vot_accuracy_frames"]) for r in mine
           if r["vot_accuracy"] is not None]
    weight = sum(w for _, w in acc)
    return {"vot_failures": failures, "vot_frames": frames,
            "vot_failure_rate": PER_FRAMES * failures / frames if frames else 0.0,
            "vot_accuracy": sum(a * w for a, w in acc) / weight if weight else None,
            "vot_accuracy_frames": weight}


class ResetRun:
    """The protocol run beside a tracker's own: it follows the tracker's answers until their
    first failure, then drives a second instance (``make()``, made then), re-initialised on
    the true box after each failure. ``check(result)`` checks each of its answers (raising if
    out of protocol). ``fails(exc, k)``, for a user's tracker, turns an exception of the second
    instance at frame ``k`` into the line saying why (``why``): from that frame (``gone_at``)
    the protocol scores it as a tracker that never answers, and the tracker's own run goes
    on. Without ``fails`` (a built-in tracker: a bug) the exception propagates."""

    def __init__(self, n: int, make, frame_size: tuple[int, int], check=lambda r: r,
                 fails=None) -> None:
        self.log = ResetLog(n)
        self.make, self.check, self.fails, self.frame_size = make, check, fails, frame_size
        self.tracker = None
        self.follows = True  # the tracker's own answers are this run's until a failure
        self.gone_at: int | None = None
        self.why: str | None = None

    def start(self, k: int) -> None:
        self.log.init(k)

    def _call(self, k: int, fn):
        """``fn()``, or None with the instance gone if a user's tracker raised in it."""
        try:
            return fn()
        except Exception as exc:
            if self.fails is None:
                raise
            self.gone_at, self.why = k, self.fails(exc, k)
            return None

    def step(self, k: int, frame, own_box: np.ndarray, truth_box: np.ndarray, judged: bool,
             fully_visible: bool, start_box) -> None:
        """Frame ``k``: ``own_box`` is the tracker's own scored box (used while following);
        ``start_box`` the (x, y, w, h) a re-initialisation starts from (when due)."""
        log = self.log
        if self.gone_at is not None:
            return
        if self.follows:
            log.track(k, own_box, truth_box, judged, self.frame_size)
            self.follows = not log.failed
        elif log.due(k, fully_visible):
            if self.tracker is None:
                self.tracker = self._call(k, self.make)
            if self.tracker is not None and \
                    self._call(k, lambda: self.check(self.tracker.init(frame, start_box))):
                log.init(k)
        elif log.failed:
            log.skip(k)
        else:
            r = self._call(k, lambda: self.check(self.tracker.update(frame)))
            if r is not None:
                log.track(k, overlap.scored_box(r.centroid, r.box, r.lost), truth_box, judged,
                          self.frame_size)

    def finish(self, fully: np.ndarray, judged: np.ndarray) -> ResetLog:
        """The log, the frames from a failed instance's ``gone_at`` scored as never answered
        (``fully``: (N,) frames where the hand is fully visible)."""
        if self.gone_at is not None:
            never_answers(self.log, self.gone_at, fully, judged)
        return self.log


def never_answers(log: ResetLog, first: int, fully: np.ndarray, judged: np.ndarray) -> None:
    """``log`` from frame ``first`` on as a tracker that never answers would have it: failing
    at each judged frame it tracks, started again when due (at a frame of ``fully``, where
    the hand is fully visible)."""
    log.codes[first:], log.boxes[first:] = BEFORE, np.nan
    for k in range(first, len(log.codes)):
        if log.due(k, bool(fully[k])):
            log.init(k)
        elif log.failed:
            log.skip(k)
        elif judged[k]:
            log.codes[k], log.wait_until = FAILURE, k + SKIP_FRAMES
        else:
            log.codes[k] = TRACKED


def worst(start: int, fully: np.ndarray, judged: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray]:
    """(codes, boxes) of a tracker that never answers, under the protocol, from ``start``
    (how a run that failed is scored; ``fully``: frames where the hand is fully visible)."""
    log = ResetLog(len(fully))
    log.init(start)
    never_answers(log, start + 1, fully, judged)
    return log.codes, log.boxes
