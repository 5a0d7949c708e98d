"""Scoring on hand-made trajectories with known loss frames."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.scoring import score


def test_start_frame_is_the_first_fully_visible_frame():
    assert score.start_frame(np.array([0.0, 0.7, 1.0, 1.0])) == 2
    assert score.start_frame(np.array([0.0, 0.9])) is None


@pytest.mark.parametrize("on, start, length", [
    ([1, 1, 1, 0, 1, 1], 0, 3),   # frames 0, 1, 2 tracked; off at 3
    ([0, 0, 1, 1, 1, 1], 2, 4),   # starts at 2, never lost: 2..5
    ([1, 0, 1, 1], 0, 1),         # off at the first update
    ([1, 1, 0, 1], 1, 1),         # starts at 1, off at 2
])
def test_tracking_length_counts_from_the_start_until_the_first_miss(on, start, length):
    assert score.tracking_length(np.array(on, bool), start) == length


def test_precision_counts_frames_with_a_visible_hand_only():
    assert score.precision(np.array([5.0, 25.0, np.nan, 10.0])) == pytest.approx(2 / 3)
    assert score.precision(np.array([np.nan])) == 0.0
    curve = score.precision_curve(np.array([1.0, 3.0, 30.0]), np.array([0.0, 2.0, 40.0]))
    np.testing.assert_allclose(curve, [0, 1 / 3, 1])


def _run(on_hand, over_face=None, lost=None, speed=None, posture=None, light=None):
    n = len(on_hand)
    truth = np.c_[np.arange(n) * 2.0, np.full(n, 50.0)]
    centroids = truth + np.c_[np.linspace(0, 30, n), np.zeros(n)]  # error grows 0..30 px
    return score.score_run(
        start=1, centroids=centroids, on_hand=np.array(on_hand, bool),
        lost=np.zeros(n, bool) if lost is None else np.array(lost, bool),
        truth_centroids=truth, visible=np.r_[0.5, np.ones(n - 1)],
        over_face=np.zeros(n, bool) if over_face is None else np.array(over_face, bool),
        speed=np.zeros(n) if speed is None else np.array(speed, float),
        posture=["open"] * n if posture is None else posture,
        light=np.ones(n) if light is None else np.array(light, float), seconds=0.02)


def test_score_run_on_a_hand_made_trajectory():
    r = _run([0, 1, 1, 1, 1, 0, 0, 1, 1, 1, 1], over_face=[0] * 5 + [1] * 6)
    assert r["start"] == 1 and r["tracked_frames"] == 4 and r["lost_at"] == 5
    assert r["lost_cause"] == "over_face"
    assert r["on_hand_fraction"] == pytest.approx(8 / 10)
    # Errors 3..30 px over frames 1..10: 3, 6, ..., 18 are within 20 px: 6 of 10.
    assert r["precision_20px"] == pytest.approx(0.6)
    assert r["mean_center_error_px"] == pytest.approx(16.5)
    assert r["ms_per_frame"] == pytest.approx(20 / 9, abs=1e-3)  # 20 ms over 9 updates


def test_a_tracker_that_declares_itself_lost_is_lost_there():
    r = _run([1] * 8, lost=[0, 0, 0, 1, 1, 1, 1, 1])
    assert r["tracked_frames"] == 2 and r["lost_at"] == 3


def test_never_lost_has_no_loss_frame_or_cause():
    r = _run([1] * 8)
    assert r["tracked_frames"] == 7 and r["lost_at"] is None and r["lost_cause"] is None


def test_loss_causes_name_what_was_happening():
    n = 40
    r = _run([1] * 30 + [0] * 10, speed=[0] * 25 + [30] * 15,
             posture=["open"] * 22 + ["fist"] * 18, light=[1.0] * 20 + [0.7] * 20)
    assert r["lost_at"] == 30
    assert r["lost_cause"] == "quick_motion+posture_change+lighting_change"
    assert len(_run([1] * n)["precision_curve"]) == len(score.CURVE_PX)


def test_flicker_is_not_a_lighting_change():
    flicker = 1 + 0.04 * np.sin(2 * np.pi * 10 * np.arange(40) / 30)  # a 10 Hz beat, +/- 4 %
    r = _run([1] * 30 + [0] * 10, light=flicker)
    assert r["lost_cause"] == "other"


def test_saved_masks_are_looked_up_pixel_by_pixel_as_saved(tmp_path):
    from handsim.eval.formats.masks import load_masks, save_masks

    masks = np.random.default_rng(0).random((3, 37, 53)) < 0.4  # a width not a multiple of 8
    save_masks(tmp_path / "m.npz", list(masks))
    packed = load_masks(tmp_path / "m.npz")
    assert len(packed) == 3
    got = np.array([[[packed.contains(k, x, y) for x in range(53)] for y in range(37)]
                    for k in range(3)])
    assert np.array_equal(got, masks)
    assert not packed.contains(0, -1, 0) and not packed.contains(0, 53, 0)
