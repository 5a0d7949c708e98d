"""IoU, the success curve and its AUC, on cases computed by hand."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.scoring import overlap

FRAME = (640, 480)


def _iou(a, b, frame=FRAME):
    return float(overlap.iou(np.array([a], float), np.array([b], float), frame)[0])


def test_iou_of_boxes_computed_by_hand():
    assert _iou((10, 10, 20, 20), (10, 10, 20, 20)) == pytest.approx(1.0)
    assert _iou((0, 0, 10, 10), (20, 20, 10, 10)) == 0.0
    # Half of one 10x10 box over another: 50 / (100 + 100 - 50).
    assert _iou((0, 0, 10, 10), (5, 0, 10, 10)) == pytest.approx(1 / 3)
    # One box inside another: 25 / 100.
    assert _iou((0, 0, 10, 10), (0, 0, 5, 5)) == pytest.approx(0.25)


def test_a_missing_or_empty_box_overlaps_nothing():
    assert _iou((np.nan,) * 4, (0, 0, 10, 10)) == 0.0
    assert _iou((0, 0, 0, 0), (0, 0, 0, 0)) == 0.0
    assert _iou((5, 5, 0, 10), (0, 0, 10, 10)) == 0.0


def test_boxes_are_bounded_by_the_frame_as_got10k_bounds_them():
    # Left of the frame, x is clipped to 0 and the width kept: (0, 0, 20, 10) against itself.
    assert _iou((-10, 0, 20, 10), (0, 0, 20, 10)) == pytest.approx(1.0)
    # Past the right edge the width is cut to the frame: (630, 0, 10, 10) vs (630, 0, 10, 10).
    assert _iou((630, 0, 40, 10), (630, 0, 10, 10)) == pytest.approx(1.0)
    b = overlap.bounded(np.array([[-10.0, 470.0, 20.0, 40.0]]), FRAME)
    assert b.tolist() == [[0.0, 470.0, 20.0, 10.0]]


def test_scored_boxes_are_the_reported_size_around_the_centroid():
    got = overlap.scored_boxes(np.array([[50.0, 40.0], [1.0, 1.0]]),
                               np.array([[0.0, 0.0, 20.0, 10.0], [0.0, 0.0, 4.0, 4.0]]),
                               np.array([True, False]))
    assert got[0].tolist() == [40.0, 35.0, 20.0, 10.0]
    assert np.isnan(got[1]).all()


def test_the_success_curve_counts_ious_strictly_above_each_threshold():
    curve = overlap.success_curve(np.array([0.0, 0.5, 1.0]))
    assert len(curve) == 21 and curve[0] == pytest.approx(2 / 3)  # 0 is not above 0
    assert curve[10] == pytest.approx(1 / 3)  # 0.5 is not above 0.5
    assert curve[-1] == 0.0  # nothing is above 1
    fig = overlap.success(np.array([0.0, 0.5, 1.0]))
    # AUC: the mean of the 21 shares; 0.5 exceeds thresholds 0..0.45 (10), 1.0 all but 1 (20).
    assert fig["success_auc"] == pytest.approx((10 + 20) / 3 / 21)
    assert fig["mean_iou"] == pytest.approx(0.5) and fig["success_frames"] == 3


def test_runs_pool_by_their_frames():
    a, b = overlap.success(np.array([1.0])), overlap.success(np.array([0.0, 0.0, 0.0]))
    both = overlap.pooled([a, b])
    alone = overlap.success(np.array([1.0, 0.0, 0.0, 0.0]))
    assert both["success_auc"] == pytest.approx(alone["success_auc"])
    assert both["mean_iou"] == pytest.approx(0.25) and both["success_frames"] == 4
    assert overlap.pooled([])["success_frames"] == 0
