"""A frame without an answer is a miss in every metric, and a failed run scores 0 in all."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.scoring import score

N = 11  # frames 0..10; the hand half in view at 0, start at 1, 10 judged frames from there
DIAGONAL = 800.0  # [px] of the 640x480 frame: the error of a frame without an answer


def _run(centroids=None, lost=None, on_hand=None, **kwargs):
    truth = np.c_[np.arange(N) * 2.0, np.full(N, 50.0)]
    c = truth.copy() if centroids is None else np.asarray(centroids, float)
    return score.score_run(
        start=1, centroids=c, on_hand=np.ones(N, bool) if on_hand is None else on_hand,
        lost=np.zeros(N, bool) if lost is None else np.asarray(lost, bool),
        truth_centroids=truth, visible=np.r_[0.5, np.ones(N - 1)], over_face=np.zeros(N, bool),
        speed=np.zeros(N), posture=["open"] * N, light=np.ones(N), seconds=0.01, **kwargs)


def test_a_tracker_that_answers_nothing_scores_worst():
    c = np.full((N, 2), np.nan)
    c[1] = (2.0, 50.0)  # the start frame: the true centroid, as the bench sets it
    r = _run(c, lost=[0, 0] + [1] * (N - 2), on_hand=np.r_[0, 1, np.zeros(N - 2)].astype(bool))
    # 10 judged frames from the start; only the start frame (error 0) is within 20 px.
    assert r["precision_20px"] == pytest.approx(0.1)
    assert r["precision_curve"] == [0.1] * len(score.CURVE_PX)
    assert r["mean_center_error_px"] == pytest.approx(9 * DIAGONAL / 10)
    assert r["on_hand_fraction"] == pytest.approx(0.1) and r["tracked_frames"] == 1


def test_lost_frames_are_misses_even_with_a_centroid_on_the_hand():
    # Exactly on the truth throughout, but declared lost from frame 4 on: 3 of 10 answered.
    r = _run(lost=[0] * 4 + [1] * (N - 4))
    assert r["precision_20px"] == pytest.approx(0.3)
    assert r["mean_center_error_px"] == pytest.approx(7 * DIAGONAL / 10)
    assert r["on_hand_fraction"] == pytest.approx(0.3) and r["lost_at"] == 4


def test_a_non_finite_answer_is_a_miss_and_the_mean_error_stays_finite():
    truth = np.c_[np.arange(N) * 2.0, np.full(N, 50.0)]
    c = truth + (10.0, 0.0)
    c[1] = truth[1]
    c[5] = (np.inf, np.inf)
    c[6] = (np.nan, 3.0)
    r = _run(c)
    # Errors: 0 at the start, 10 px on 7 frames, the diagonal on 2.
    assert r["precision_20px"] == pytest.approx(0.8)
    assert r["mean_center_error_px"] == pytest.approx((7 * 10 + 2 * DIAGONAL) / 10)
    assert r["on_hand_fraction"] == pytest.approx(0.8) and r["lost_at"] == 5


def test_the_miss_error_is_the_diagonal_of_the_frame_given():
    c = np.full((N, 2), np.nan)
    c[1] = (2.0, 50.0)
    r = _run(c, frame_size=(300, 400))
    assert r["mean_center_error_px"] == pytest.approx(9 * 500 / 10)


def test_a_failed_run_scores_zero_in_every_metric():
    r = _run(failed_at=6)  # on the truth until it raised at frame 6
    assert r["tracked_frames"] == 0 and r["on_hand_fraction"] == 0
    assert r["precision_20px"] == 0 and r["precision_curve"] == [0] * len(score.CURVE_PX)
    assert r["mean_center_error_px"] == pytest.approx(DIAGONAL)
    assert r["lost_at"] == 6 and r["lost_cause"] == "failed"
    assert r["judged_frames"] == 10


def test_precision_counts_an_infinite_error_as_a_miss():
    assert score.precision(np.array([5.0, np.inf, np.nan, 30.0])) == pytest.approx(1 / 3)
