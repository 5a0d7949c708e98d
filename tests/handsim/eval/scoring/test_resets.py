"""VOT's reset protocol: failures, re-initialisation after SKIP_FRAMES, accuracy after the
burn-in, on runs scripted frame by frame."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.scoring import resets
from tracker.api import TrackResult

FRAME = (640, 480)
HAND = np.array([100.0, 100.0, 40.0, 40.0])
FAR = np.array([400.0, 300.0, 40.0, 40.0])
EMPTY = (np.zeros((0, 2), np.float32), np.zeros(0, np.int8))


class Scripted:
    """A second instance that answers ``boxes[k]`` at frame k (it is shown the frame number)."""

    def __init__(self, boxes):
        self.boxes, self.inits = boxes, []

    def init(self, k, box):
        self.inits.append(k)
        return self._result(box)

    def update(self, k):
        return self._result(self.boxes[k])

    @staticmethod
    def _result(b):
        x, y, w, h = (float(v) for v in b)
        return TrackResult((x + w / 2, y + h / 2), (x, y, w, h), *EMPTY, False)


def _protocol(n, own, second, judged=None, visible=None):
    """Run the protocol over ``n`` frames from 0: the tracker's own boxes ``own``."""
    judged = np.ones(n, bool) if judged is None else judged
    visible = np.ones(n) if visible is None else visible
    run = resets.ResetRun(n, lambda: second, FRAME)
    run.start(0)
    for k in range(1, n):
        run.step(k, k, own[k], HAND, bool(judged[k]), visible[k] >= 1, tuple(HAND))
    return run


def test_a_failure_waits_five_frames_then_starts_again_on_the_truth():
    n = 30
    own = np.array([HAND] * 10 + [FAR] * 20)  # the tracker leaves the hand at frame 10
    second = Scripted(np.array([HAND] * n))
    run = _protocol(n, own, second)
    codes = run.log.codes
    assert codes[0] == resets.INIT and codes[10] == resets.FAILURE
    assert (codes[11:15] == resets.SKIPPED).all() and codes[15] == resets.INIT
    assert second.inits == [15] and (codes[16:] == resets.TRACKED).all()
    fig = resets.figures(codes, run.log.boxes, np.array([HAND] * n), np.ones(n, bool), FRAME)
    assert fig["vot_failures"] == 1 and fig["vot_frames"] == n
    assert fig["vot_failure_rate"] == pytest.approx(100 / n)
    # Accuracy leaves out frames 0-9 and 15-24 (burn-in), the failure and the skipped frames.
    assert fig["vot_accuracy"] == pytest.approx(1.0) and fig["vot_accuracy_frames"] == 5


def test_accuracy_is_the_mean_iou_outside_the_burn_in():
    n = 14
    half = HAND + np.array([20.0, 0, 0, 0])  # IoU 1/3 with the hand
    own = np.array([HAND] * 10 + [half] * 4)
    run = _protocol(n, own, Scripted([HAND] * n))
    fig = resets.figures(run.log.codes, run.log.boxes, np.array([HAND] * n), np.ones(n, bool),
                         FRAME)
    assert fig["vot_failures"] == 0 and fig["vot_accuracy"] == pytest.approx(1 / 3)


def test_a_frame_the_truth_does_not_judge_is_never_a_failure():
    n = 20
    own = np.array([HAND] * 5 + [FAR] * 15)
    judged = np.array([True] * 5 + [False] * 15)
    run = _protocol(n, own, Scripted([HAND] * n), judged)
    assert not (run.log.codes == resets.FAILURE).any()


def test_a_restart_waits_for_the_hand_to_be_fully_visible():
    n = 30
    own = np.array([HAND] * 5 + [FAR] * 25)
    visible = np.array([1.0] * 5 + [0.5] * 15 + [1.0] * 10)
    second = Scripted(np.array([HAND] * n))
    run = _protocol(n, own, second, visible=visible)
    assert run.log.codes[5] == resets.FAILURE and second.inits == [20]
    assert (run.log.codes[6:20] == resets.SKIPPED).all()


def test_a_tracker_that_never_answers_fails_whenever_it_can():
    n = 20
    codes, boxes = resets.worst(0, np.ones(n, bool), np.ones(n, bool))
    # Start at 0, fail at 1, skip 2-5, start at 6, fail at 7, ... start at 18, fail at 19.
    assert np.flatnonzero(codes == resets.FAILURE).tolist() == [1, 7, 13, 19]
    assert np.flatnonzero(codes == resets.INIT).tolist() == [0, 6, 12, 18]
    fig = resets.figures(codes, boxes, np.array([HAND] * n), np.ones(n, bool), FRAME)
    assert fig["vot_failures"] == 4 and fig["vot_accuracy"] is None


def test_runs_pool_failures_over_their_frames():
    a = {"vot_failures": 1, "vot_frames": 100, "vot_accuracy": 0.5, "vot_accuracy_frames": 10}
    b = {"vot_failures": 3, "vot_frames": 300, "vot_accuracy": 1.0, "vot_accuracy_frames": 30}
    both = resets.pooled([a, b, {"tracked_frames": 3}])
    assert both["vot_failure_rate"] == pytest.approx(1.0)
    assert both["vot_accuracy"] == pytest.approx((5 + 30) / 40)
