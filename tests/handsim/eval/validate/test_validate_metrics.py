"""The agreement metrics of ``handtrack validate``, each on cases worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from handsim.eval.validate import metrics as m


def pair(clip="c", tracker="t", frames=100, real=None, twin=None, real_tracked=0,
         twin_tracked=0):
    return {"clip": clip, "tracker": tracker, "frames": frames, "real_lost_at": real,
            "twin_lost_at": twin, "real_tracked": real_tracked, "twin_tracked": twin_tracked,
            "real_on_hand": 1.0, "twin_on_hand": 1.0}


@pytest.mark.parametrize("frames, expected", [(40, 15.0), (150, 15.0), (151, 15.1),
                                              (324, 32.4)])
def test_the_window_is_15_frames_or_a_tenth_of_the_clip(frames, expected):
    assert m.window(frames) == pytest.approx(expected)


def test_on_target_needs_an_answer_inside_the_box_its_right_and_bottom_edges_out():
    boxes = np.array([[10, 10, 20, 20]] * 5 + [[np.nan] * 4], float)
    centroids = np.array([[10, 10], [29.9, 29.9], [30, 20], [20, 20], [np.nan, 20], [20, 20]])
    lost = np.array([False, False, False, True, False, False])
    assert m.on_target(centroids, lost, boxes).tolist() == [True, True, False, False, False,
                                                            False]


def test_a_run_counts_judged_frames_to_its_first_judged_miss():
    hits = np.array([False, True, False, True, False, True])  # start forced on target
    judged = np.array([True, True, False, True, True, True])  # frame 2's miss is not judged
    assert m.run_metrics(hits, judged, 0) == {"tracked": 3, "lost_at": 4, "on_hand": 0.8}
    assert m.run_metrics(np.ones(6, bool), judged, 1) == {"tracked": 4, "lost_at": None,
                                                          "on_hand": 1.0}


def test_losses_agree_within_the_window_and_only_when_both_happen():
    assert m.agree(50, 65, 100) and m.agree(65, 50, 100)
    assert not m.agree(50, 66, 100)
    assert not m.agree(50, None, 100) and not m.agree(None, 50, 100)
    assert not m.agree(None, None, 100)


PAIRS = [pair(tracker="a", real=50, twin=60),     # reproduced (10 <= 15)
         pair(tracker="b", real=50, twin=70),     # elsewhere (20 > 15): missed and spurious
         pair(tracker="c", real=None, twin=30),   # spurious
         pair(tracker="d", real=10, twin=None),   # missed
         pair(tracker="e")]                       # neither lost: counts in neither


def test_reproduced_is_the_share_of_real_losses_the_twin_shows_within_the_window():
    assert m.reproduced(PAIRS) == pytest.approx(1 / 3)  # a of a, b, d


def test_spurious_is_the_share_of_twin_losses_real_footage_does_not_show():
    assert m.spurious(PAIRS) == pytest.approx(2 / 3)  # b, c of a, b, c


def test_with_nothing_to_count_a_share_is_none_not_zero():
    kept = [pair(), pair(tracker="u")]
    assert m.reproduced(kept) is None and m.spurious(kept) is None
    assert m.reproduced([]) is None and m.spurious([]) is None


def test_totals_sum_each_trackers_lengths_over_clips():
    pairs = [pair("x", "a", real_tracked=10, twin_tracked=4),
             pair("x", "b", real_tracked=3, twin_tracked=5),
             pair("y", "a", real_tracked=7, twin_tracked=1)]
    assert m.totals(pairs, "real") == {"a": 17, "b": 3}
    assert m.totals(pairs, "twin") == {"a": 5, "b": 5}


def test_the_tie_is_the_window_of_all_clips_taken_as_one():
    pairs = [pair("x", "a", frames=100), pair("x", "b", frames=100),
             pair("y", "a", frames=300), pair("y", "b", frames=300)]
    assert m.tie_frames(pairs) == pytest.approx(40.0)  # 10 % of 400 frames
    assert m.tie_frames([pair("x", frames=60)]) == 15.0


def test_tau_b_is_one_for_the_same_order_and_minus_one_for_the_reverse():
    assert m.tau_b([1, 2, 3, 4], [10, 20, 30, 40]) == pytest.approx(1.0)
    assert m.tau_b([1, 2, 3, 4], [40, 30, 20, 10]) == pytest.approx(-1.0)


def test_tau_b_counts_values_within_the_tie_as_tied():
    # twin's 10 and 12 tie (|2| <= 5): pairs (0,2), (1,2) concordant, (0,1) neither;
    # tau-b = 2 / sqrt((3 - 0) * (3 - 1)).
    assert m.tau_b([10, 20, 30], [10, 12, 40], tie=5) == pytest.approx(2 / math.sqrt(6))


def test_tau_b_without_a_tolerance_is_scipys_tau_b():
    real, twin = [1, 2, 2, 3, 5], [1, 3, 2, 2, 4]
    assert m.tau_b(real, twin) == pytest.approx(stats.kendalltau(real, twin).statistic)


def test_tau_b_is_undefined_when_one_side_ties_everything_or_there_is_one_item():
    assert m.tau_b([10, 11, 12], [1, 2, 3], tie=5) is None
    assert m.tau_b([1], [1]) is None
    assert m.tau_b([], []) is None


def test_tau_b_leaves_out_items_without_a_finite_value():
    assert m.tau_b([1, 2, np.nan, 3], [1, 2, 5, 3]) == pytest.approx(1.0)


def test_the_replay_error_is_in_real_hand_widths_on_judged_frames():
    twin = np.array([[10.0, 0.0], [3.0, 4.0], [100.0, 100.0], [0.0, 0.0]])
    truth = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [np.nan, np.nan]])
    boxes = np.array([[0, 0, 20, 30], [0, 0, 10, 10], [0, 0, 10, 10], [np.nan] * 4])
    judged = np.array([True, True, False, True])  # frame 2 not judged; 3 has no truth
    e = m.replay_errors(twin, truth, boxes, judged)
    assert e.tolist() == pytest.approx([0.5, 0.5])
    assert m.median(e) == pytest.approx(0.5)
    assert m.median([]) is None and m.median([np.nan]) is None


def test_the_summary_counts_what_the_shares_are_made_of():
    pairs = [pair("x", "a", real=50, twin=60, real_tracked=50, twin_tracked=60),
             pair("x", "b", real=None, twin=30, real_tracked=90, twin_tracked=30)]
    s = m.summary(pairs, [0.1, 0.3, np.nan])
    assert (s["reproduced"], s["spurious"]) == (1.0, 0.5)
    assert (s["real_losses"], s["reproduced_losses"], s["twin_losses"],
            s["spurious_losses"]) == (1, 1, 2, 1)
    assert s["tau"] == pytest.approx(-1.0)  # real: b > a by 40 > 15; twin: a > b by 30
    assert s["replay_error_hw"] == pytest.approx(0.2)
    assert s["totals"] == {"real": {"a": 50, "b": 90}, "twin": {"a": 60, "b": 30}}
    empty = m.summary([], [])
    assert empty["tau"] is None and empty["replay_error_hw"] is None


def test_a_twins_verdict_is_its_median_seeds_run():
    from handsim.eval.validate.runner import median_run

    runs = [{"tracked": 40, "lost_at": 45}, {"tracked": 12, "lost_at": 17},
            {"tracked": 73, "lost_at": None}]
    assert median_run(runs) is runs[0]
    assert median_run(runs[:1]) is runs[0]
    tied = [{"tracked": 5}, {"tracked": 5}, {"tracked": 9}]
    assert median_run(tied) is tied[1]
