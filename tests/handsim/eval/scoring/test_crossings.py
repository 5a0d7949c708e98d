"""Crossings of the two hands on hand-made box tracks with known onsets and outcomes."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.scoring import crossings as cx
from handsim.eval.scoring.crossings import Crossing

#: The target's box in every test: x 100..140, y 100..140.
TARGET = (100, 100, 40, 40)
APART, OVER, HIDDEN = 0, 90, None  # the other hand's x: clear of the target, over it, unseen


def _track(xs, box=TARGET):
    """(N, 4) boxes of a 40 x 40 hand at y = 100 and each x (None: not seen, a zero box)."""
    return np.array([(0, 0, 0, 0) if x is None else (x, box[1], box[2], box[3]) for x in xs])


def _still(n, hidden=()):
    """The target standing at TARGET for ``n`` frames, not seen at the frames ``hidden``."""
    return _track([None if k in hidden else TARGET[0] for k in range(n)])


def test_boxes_overlap_only_with_a_positive_shared_area():
    other = np.array([(140, 100, 40, 40),   # shares the right edge only
                      (139, 100, 40, 40),   # one pixel column in common
                      (100, 60, 40, 40),    # shares the top edge only
                      (110, 110, 5, 5),     # inside
                      (110, 110, 0, 40),    # empty
                      (0, 0, 0, 0)])        # not seen
    got = cx.overlapping(np.tile(TARGET, (6, 1)), other)
    assert got.tolist() == [False, True, False, True, False, False]


def test_an_onset_is_where_the_boxes_begin_to_overlap_after_not_overlapping():
    other = _track([OVER, APART, APART, OVER, OVER, APART, OVER, APART])
    # Frame 0 overlaps with nothing apart before it: no onset there.
    assert cx.onsets(_still(8), other).tolist() == [3, 6]


def test_a_hand_hidden_in_a_crossing_makes_one_crossing_not_two():
    # The other hand passes wholly behind the target at frames 2-3 (its box empty), then out.
    other = _track([APART, OVER, HIDDEN, HIDDEN, OVER, APART])
    assert cx.onsets(_still(6), other).tolist() == [1]
    # The target hidden behind the other hand keeps the crossing going too.
    assert cx.onsets(_still(6, hidden={2, 3}), _track([APART] + [OVER] * 4 + [APART])
                     ).tolist() == [1]


def test_a_hand_that_left_apart_and_comes_back_over_the_target_starts_a_crossing():
    other = _track([APART, HIDDEN, HIDDEN, OVER, OVER])
    assert cx.onsets(_still(5), other).tolist() == [3]
    # Not seen before it comes in over the target: it was apart (out of view) until then.
    assert cx.onsets(_still(4), _track([HIDDEN, OVER, OVER, APART])).tolist() == [1]


def test_no_other_hand_means_no_crossing():
    assert cx.onsets(_still(30), np.zeros((30, 4), int)).tolist() == []
    assert cx.summary(cx.crossings(_still(30), np.zeros((30, 4), int), np.ones(30, bool))) == \
        {"crossings": 0, "met": 0, "held": 0, "share": None}


def test_each_crossing_is_judged_lag_frames_after_its_onset():
    n = 40
    other = _track([APART] * 2 + [OVER] * 3 + [APART] * 15 + [OVER] * 3 + [APART] * 17)
    on = np.ones(n, bool)
    on[12] = False  # off the target 10 frames after the first onset (2), back at 13
    got = cx.crossings(_still(n), other, on)
    assert cx.CROSSING_LAG == 10
    assert got == [Crossing(2, True, 12, False), Crossing(20, True, 30, True)]
    assert cx.summary(got) == {"crossings": 2, "met": 2, "held": 1, "share": 0.5}


def test_a_crossing_whose_clip_ends_before_the_lag_is_not_judged():
    other = _track([APART] * 5 + [OVER] * 3 + [APART] * 7)  # onset 5 of 15 frames: 15 is past
    got = cx.crossings(_still(15), other, np.ones(15, bool))
    assert got == [Crossing(5, True, None, None)]
    assert cx.summary(got) == {"crossings": 0, "met": 0, "held": 0, "share": None}
    # One frame longer, it is judged at the last frame.
    got = cx.crossings(_still(16), _track([APART] * 5 + [OVER] * 3 + [APART] * 8),
                       np.ones(16, bool))
    assert got == [Crossing(5, True, 15, True)]


def test_a_target_unseen_at_the_lag_is_judged_when_it_is_seen_again():
    n = 20
    other = _track([APART] + [OVER] * 3 + [APART] * 16)
    on = np.zeros(n, bool)
    on[[1, 14]] = True  # the answers at the unseen frames 11-13 do not count
    got = cx.crossings(_still(n, hidden={11, 12, 13}), other, on)
    assert got == [Crossing(1, True, 14, True)]
    # Unseen from the lag to the end: not judged.
    got = cx.crossings(_still(n, hidden=set(range(11, n))), other, on)
    assert got == [Crossing(1, True, None, None)]


def test_a_tracker_off_the_target_at_the_onset_has_not_met_the_crossing():
    n = 30
    other = _track([APART] * 3 + [OVER] * 2 + [APART] * 10 + [OVER] * 2 + [APART] * 13)
    on = np.ones(n, bool)
    on[3] = False  # lost before the first crossing, back on the target before the second
    got = cx.crossings(_still(n), other, on)
    assert [(c.onset, c.met, c.held) for c in got] == [(3, False, True), (15, True, True)]
    assert cx.summary(got) == {"crossings": 2, "met": 1, "held": 1, "share": 1.0}


@pytest.mark.parametrize("lag, judged_at", [(1, 3), (5, 7)])
def test_the_lag_is_a_parameter(lag, judged_at):
    other = _track([APART, APART, OVER, OVER, APART, APART, APART, APART])
    got = cx.crossings(_still(8), other, np.ones(8, bool), lag=lag)
    assert [c.judged_at for c in got] == [judged_at]
