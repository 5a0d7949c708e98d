"""The colour-and-motion likelihood map and what is read from it; placement; particles."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tracker import colour, flock, likelihood, particles


def test_still_skin_counts_the_floor_moving_skin_all_of_it():
    skin = np.ones((20, 40), np.float32)
    prev = np.zeros((20, 40), np.uint8)
    gray = prev.copy()
    gray[:, 30:] = 100  # the right part changed
    L = likelihood.skin_motion(skin, gray, prev, threshold=12, floor=0.5)
    assert L[10, 5] == 0.5 and L[10, 35] == 1.0


def test_still_skin_on_the_face_weighs_its_own_floor_moving_skin_there_all_of_it():
    skin = np.ones((20, 40), np.float32)
    prev = np.zeros((20, 40), np.uint8)
    gray = prev.copy()
    gray[:, 30:] = 100
    floor = likelihood.floor_map(skin.shape, 0.5, 0.0, np.array([20.5, -3.0, 60.0, 10.2]))
    assert floor[0, 19] == 0.5 and floor[0, 20] == 0.0 and floor[10, 20] == 0.0
    assert floor[11, 25] == 0.5
    L = likelihood.skin_motion(skin, gray, prev, threshold=12, floor=floor)
    assert L[5, 5] == 0.5 and L[5, 25] == 0.0 and L[5, 35] == 1.0 and L[15, 25] == 0.5
    # A number and a map of it give the same L.
    plain = likelihood.skin_motion(skin, gray, prev, 12, 0.5)
    assert np.array_equal(plain, likelihood.skin_motion(skin, gray, prev, 12,
                                                        np.full(skin.shape, 0.5, np.float32)))


@settings(max_examples=40, deadline=None)
@given(cx=st.floats(-10, 60), cy=st.floats(-10, 40), w=st.integers(1, 30), h=st.integers(1, 30))
def test_window_means_are_the_mean_of_the_clipped_window(cx, cy, w, h):
    L = np.random.default_rng(0).random((30, 50)).astype(np.float32)
    got = likelihood.window_means(cv2.integral(L, sdepth=cv2.CV_64F), np.array([[cx, cy]]),
                                  np.array([w, h]))[0]
    x0, x1 = (int(np.clip(np.round(v), 0, 50)) for v in (cx - w / 2, cx + w / 2))
    y0, y1 = (int(np.clip(np.round(v), 0, 30)) for v in (cy - h / 2, cy + h / 2))
    want = L[y0:y1, x0:x1].mean() if x1 > x0 and y1 > y0 else 0.0
    assert abs(got - want) < 1e-5


def test_blobs_are_found_with_their_centre_area_and_mean():
    L = np.zeros((60, 80), np.float32)
    L[10:20, 10:30] = 0.8   # 200 px
    L[40:50, 60:65] = 0.4   # 50 px
    centres, areas, means, boxes = likelihood.blobs(L, 0.3)
    order = np.argsort(-areas)
    assert areas[order].tolist() == [200, 50]
    assert np.allclose(centres[order[0]], (19.5, 14.5)) and np.allclose(means[order], [0.8, 0.4])
    assert boxes[order].tolist() == [[10, 10, 20, 10], [60, 40, 5, 10]]


def test_only_blobs_cut_by_the_border_are_on_the_edge():
    boxes = np.array([[0, 10, 5, 5], [10, 10, 5, 5], [70, 10, 10, 5], [30, 50, 5, 10],
                      [30, 0, 3, 3]])
    assert likelihood.on_edge(boxes, (60, 80)).tolist() == [True, False, True, True, True]


def test_a_hand_predicted_past_any_edge_is_leaving():
    assert not likelihood.leaving((320, 240), (480, 640))
    assert all(likelihood.leaving(p, (480, 640)) for p in
               ((-1, 240), (640, 240), (320, -0.5), (320, 481)))


def test_blob_scores_prefer_a_hand_sized_blob_near_the_last_position():
    centres = np.array([[10.0, 10.0], [100.0, 10.0], [12.0, 12.0], [14.0, 10.0]])
    areas = np.array([100.0, 100.0, 3.0, 5000.0])  # hand, hand far away, a speck, a wall
    scores = likelihood.blob_scores(centres, areas, np.full(4, 0.7), near=(10, 10), area=100,
                                    gate=30)
    assert np.argmax(scores) == 0 and scores[1] < scores[0] / 10
    assert scores[2] == 0 and scores[3] == 0


def test_every_is_the_strided_slice():
    a = np.random.default_rng(0).integers(0, 255, (241, 333, 3), np.uint8)
    for s in (1, 2, 4):
        e = likelihood.every(a, s)
        h, w = e.shape[:2]
        assert np.array_equal(e, a[: h * s: s, : w * s: s]) and (h, w) == (241 // s, 333 // s)


def test_place_many_lands_on_skin_inside_the_box():
    skin = np.zeros((100, 100))
    skin[40:60, 50:70] = 1.0

    def prob(c):
        return skin[c[:, 1].astype(int), c[:, 0].astype(int)]

    pts = flock.place_many(30, np.array([60.0, 50.0]), (40, 40), prob,
                           np.random.default_rng(0), (100, 100))
    assert pts.shape == (30, 2) and (prob(pts) == 1).mean() > 0.9
    assert (np.abs(pts - (60, 50)) <= 20).all()


def test_the_colour_model_learns_from_the_pixels_around_the_points_only():
    frame = np.zeros((200, 200, 3), np.uint8)
    frame[:, :100] = (200, 120, 90)   # skin on the left
    frame[:, 100:] = (90, 200, 120)   # green on the right
    left = np.array([[50.0, 100.0], [60.0, 110.0]])
    model = colour.learn_hue_sat_at(frame, left, 2, (30, 80, 140, 60))
    probs = model.prob_at(frame, np.array([[20.0, 20.0], [180.0, 20.0]]))
    assert probs[0] > 0.5 and probs[1] < 0.5
    other = colour.learn_hue_sat_at(frame, left + (100, 0), 2, (130, 80, 60, 60))
    assert np.array_equal(colour.blend(model, other, 0.0).hist, model.hist)
    assert np.allclose(colour.blend(model, other, 1.0).hist, other.hist)


def test_particle_weights_and_drift():
    w = particles.weights(np.array([0.2, 0.8, 0.8]), 12.0)
    assert np.isclose(w.sum(), 1) and w[1] == w[2] > w[0]
    pos, vel = particles.drift(np.zeros((3, 2)), np.ones((3, 2)), 0.0, 0.0, 0.5,
                               np.random.default_rng(0))
    assert np.array_equal(pos, np.ones((3, 2))) and np.array_equal(vel, np.full((3, 2), 0.5))


def test_one_window_centroid_is_one_mean_shift_step():
    from tracker.likelihood import mean_shift, window_centroid

    L = np.random.default_rng(0).random((80, 100)).astype(np.float32)
    for c in ([40.3, 30.7], [5.0, 4.0], [97.0, 70.0]):
        c = np.array(c)
        size = np.array([30.0, 24.0])
        assert np.allclose(window_centroid(L, c, size), mean_shift(L, c[None], size[None], 1)[0][0])


def test_the_window_centroid_moves_onto_the_skin():
    from tracker.likelihood import window_centroid

    L = np.zeros((60, 60), np.float32)
    L[20:40, 30:50] = 1.0  # a blob right of the window's centre
    out = window_centroid(L, np.array([30.0, 30.0]), np.array([40.0, 40.0]))
    assert out == pytest.approx([40.0, 30.0])
    empty = np.zeros((60, 60), np.float32)
    assert window_centroid(empty, np.array([10.0, 12.0]), np.array([8.0, 8.0])).tolist() == [10, 12]


def test_a_window_cut_by_the_frame_is_moved_to_its_half_against_the_edge():
    shape = (480, 640)
    centre, size = likelihood.edge_window((300, 240), (100, 120), shape)  # inside: unchanged
    assert centre.tolist() == [300, 240] and size.tolist() == [100, 120]
    centre, size = likelihood.edge_window((300, 40), (100, 120), shape)   # cut at the top
    assert centre.tolist() == [300, 30] and size.tolist() == [100, 60]
    centre, size = likelihood.edge_window((620, 460), (100, 120), shape)  # bottom-right corner
    assert centre.tolist() == [615, 450] and size.tolist() == [50, 60]


def test_the_map_step_keeps_the_hand_as_many_map_px_across_however_near_it_is():
    # A hand twice as near is twice as big: the map takes every other pixel more.
    assert likelihood.map_scale(np.array([130.0, 170.0]), 40) == 3
    assert likelihood.map_scale(np.array([260.0, 340.0]), 40) == 6
    assert likelihood.map_scale(np.array([30.0, 50.0]), 40) == 1  # never coarser than the frame
    for w in (40.0, 97.0, 300.0):
        s = likelihood.map_scale(np.array([w, 2 * w]), 40)
        assert 40 <= w / s < 80


def test_motion_spreads_the_same_frame_distance_on_any_map_step():
    # One moving pixel on a map of every s-th pixel: the motion mark covers about 4 frame px
    # either way whatever s is (at s = 2, MSEPF's 5 x 5 square).
    for s, side in ((1, 9), (2, 5), (3, 3), (10, 1)):
        gray = np.zeros((21, 21), np.uint8)
        gray[10, 10] = 200
        skin = np.ones((21, 21), np.float32)
        L = likelihood.skin_motion(skin, gray, np.zeros_like(gray), 12.0, 0.5,
                                   likelihood.spread_kernel(4.0, s))
        assert int((L == 1.0).sum()) == side * side
        assert np.all(L[L != 1.0] == 0.5)


def test_mean_shift_moments_match_explicitly_weighted_sums():
    rng = np.random.default_rng(3)
    L = rng.random((37, 53), dtype=np.float32)
    s = likelihood.moment_integrals(L)
    yy, xx = np.mgrid[0:37, 0:53]
    window = (slice(5, 20), slice(7, 31))
    got = likelihood.window_sums(s, 7, 5, 31, 20)
    want = [L[window].sum(), (L * xx)[window].sum(), (L * yy)[window].sum()]
    assert np.allclose(got, want, rtol=1e-6)
    assert np.array_equal(s[..., 0], cv2.integral(L, sdepth=cv2.CV_64F))
