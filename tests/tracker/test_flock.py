"""Each flocking rule alone, on hand-made point sets whose answers are worked out by hand."""

from __future__ import annotations

import numpy as np
import pytest

from tracker import flock

# A cross of five points: the centre is everyone's nearest.
CROSS = np.array([[0, 0], [10, 0], [-10, 0], [0, 10], [0, -10]], float)


def test_distances_are_euclidean():
    D = flock.distances(np.array([[0, 0], [3, 4]], float))
    np.testing.assert_allclose(D, [[0, 5], [5, 0]])


def test_medoid_is_the_point_with_least_summed_distance():
    # Sums: centre 40; each arm 10 + 20 + 2 * 14.14 = 58.3.
    assert flock.medoid(flock.distances(CROSS)) == 0


def test_trimmed_medoid_ignores_each_features_furthest_15_percent():
    # 20 points: 17 in a tight cluster near x=0, 3 far at x=100. The plain medoid is pulled
    # toward the far points only slightly; with the trim, the far points count for nobody.
    pts = np.vstack([np.c_[np.linspace(-8, 8, 17), np.zeros(17)], [[100, 0], [101, 0], [102, 0]]])
    D = flock.distances(pts)
    i = flock.trimmed_medoid(D)
    assert i == 8  # the middle of the cluster, x = 0
    assert flock.trimmed_medoid(D, trim=0.0) == flock.medoid(D)


def test_neighbour_sets_hold_the_radius_and_at_least_n_nby_nearest():
    pts = np.array([[0, 0], [1, 0], [2, 0], [50, 0], [60, 0]], float)
    nb = flock.neighbour_sets(flock.distances(pts), xi_nby=1.5, n_nby=2)
    # Point 0: within 1.5 only itself and 1; its 2 nearest are 1 and 2.
    assert nb[0].tolist() == [True, True, True, False, False]
    # Point 1: 0 and 2 within 1.5.
    assert nb[1].tolist() == [True, True, True, False, False]
    # Point 4 (x = 60): nothing within 1.5; its 2 nearest are 3 (10 away) and 2 (58 away).
    assert nb[4].tolist() == [False, False, True, True, True]
    # N_nby larger than the flock: everyone.
    assert flock.neighbour_sets(flock.distances(pts), 0.0, 10).all()


def test_neighbourhood_medoid_is_the_medoid_of_each_neighbour_set():
    pts = np.array([[0, 0], [1, 0], [2, 0], [50, 0], [60, 0]], float)
    D = flock.distances(pts)
    nb = flock.neighbour_sets(D, xi_nby=1.5, n_nby=2)
    mf_nby = flock.neighbourhood_medoids(D, nb)
    # N_0 = {0, 1, 2}: medoid 1.  N_4 = {2, 3, 4}: sums 2: 48+58, 3: 48+10, 4: 58+10 -> 3.
    assert mf_nby.tolist()[:3] == [1, 1, 1]
    assert mf_nby[4] == 3


def test_collision_moves_one_feature_of_each_close_pair():
    pts = np.array([[0, 0], [2, 0], [20, 0], [21, 1], [50, 50]], float)
    assert flock.colliding(flock.distances(pts), xi_col=3.0).tolist() == [1, 3]
    assert flock.colliding(flock.distances(pts), xi_col=1.0).tolist() == []


def test_collision_relocation_lands_on_skin_away_from_the_others():
    pts = np.array([[100, 100], [101, 100], [110, 100]], float)
    skin = lambda c: (c[:, 0] > 100).astype(float)  # noqa: E731  skin right of x = 100
    out = flock.place_randomly(pts, 1, np.array([100.0, 100.0]), (40, 40), skin, 3.0,
                               np.random.default_rng(0), (480, 640))
    assert out[1, 0] > 100 and np.abs(out[1] - [100, 100]).max() <= 20
    assert np.hypot(*(out[1] - out[0])) >= 3 and np.hypot(*(out[1] - out[2])) >= 3
    np.testing.assert_array_equal(out[[0, 2]], pts[[0, 2]])  # the others stay


def test_box_centring_halves_in_x_and_y_separately_until_inside():
    pts = np.array([[100, 0], [15, 9], [5, -50]], float)
    out = flock.centre_in_box(pts, np.array([0.0, 0.0]), (10, 10))
    # x 100 -> 50 -> 25 -> 12.5 -> 6.25; y 0 stays.  15 -> 7.5, 9 inside.  y -50 -> ... -6.25.
    np.testing.assert_allclose(out, [[6.25, 0], [7.5, 9], [5, -6.25]])


def test_stray_needs_to_be_far_from_mf_and_from_its_neighbourhood_medoid():
    pts = np.array([[0, 0], [1, 0], [2, 0], [50, 0], [60, 0]], float)
    D = flock.distances(pts)
    nb = flock.neighbour_sets(D, 1.5, 2)
    mf_nby = flock.neighbourhood_medoids(D, nb)
    mf = flock.medoid(D)  # sums: 0:113, 1:110, 2:109 -> 2
    assert mf == 2
    s = flock.strays(D, mf, mf_nby, xi_cen=20.0, xi_nby=5.0)
    # 3 (x=50): 48 from MF but MF_nby(3) is 3 itself -> not a stray; 4: 58 from MF, 10 from 3.
    assert s.tolist() == [False, False, False, False, True]


def test_stray_move_halves_toward_the_target_until_within_the_radius():
    """Eq. 10 by hand: 40 px away, radius 6 -> 20 -> 10 -> 5: three halvings."""
    out = flock.pull(np.array([[40.0, 0.0], [3.0, 4.0]]), np.array([0.0, 0.0]), 6.0)
    np.testing.assert_allclose(out, [[5.0, 0.0], [3.0, 4.0]])
    # Per-feature targets (MF_nby(i)).
    out = flock.pull(np.array([[10.0, 10.0]]), np.array([[10.0, 42.0]]), 8.0)
    np.testing.assert_allclose(out, [[10.0, 34.0]])  # 32 -> 16 -> 8


def test_split_test_fires_on_a_group_left_behind():
    # 33 features moving in a cluster at x = 0, 17 held 200 px away: with N_nby = 10 the held
    # group's neighbourhoods stay inside it, and their medoid is 200 px from the flock's.
    rng = np.random.default_rng(1)
    moving = rng.normal([0, 0], 8, (33, 2))
    held = rng.normal([200, 0], 8, (17, 2))
    pts = np.vstack([moving, held])
    D = flock.distances(pts)
    mf = flock.medoid(D)
    assert mf < 33
    nb = flock.neighbour_sets(D, 40.0, 10)
    mf_nby = flock.neighbourhood_medoids(D, nb)
    d = flock.split_candidates(D, mf, mf_nby, 100.0)
    assert (d[33:] > 100).all() and (d[:33] < 100).all()
    trigger = int(np.argmax(d))
    a = flock.split_members(D, nb, trigger, mf_nby, mf)
    assert a[33:].all() and not a[:33].any()  # V_a = the held group, V_b = the moving one
    # The printed eq. 11, d(i, MF_nby(i)), stays small for both compact groups.
    assert flock.split_candidates(D, mf, mf_nby, 100.0, "literal").max() < 40


def test_move_range_sums_two_halves_so_a_round_trip_is_not_still():
    """Eq. 13: out 30 px and back counts 60, not 0."""
    out_and_back = np.c_[np.r_[np.arange(0, 30, 6), np.arange(30, -1, -6)], np.zeros(11)]
    assert flock.move_range(out_and_back) == pytest.approx(60.0)
    assert flock.move_range(np.zeros((11, 2))) == 0.0
    straight = np.c_[np.arange(11) * 3.0, np.zeros(11)]
    assert flock.move_range(straight) == pytest.approx(30.0)


def test_lost_features_are_packed_and_copied_for_the_collision_rule():
    pts = np.array([[0, 0], [10, 0], [20, 0], [30, 0], [40, 0]], float)
    ok = np.array([True, False, True, False, False])
    out = flock.reseed_lost(pts, ok)
    assert out.tolist() == [[0, 0], [20, 0], [0, 0], [20, 0], [0, 0]]
    # every copy collides with an earlier feature, so the collision rule moves each of them
    assert sorted(flock.colliding(flock.distances(out), 3.0)) == [2, 3, 4]
    assert np.array_equal(flock.reseed_lost(pts, np.zeros(5, bool)), pts)


def test_a_split_output_follows_the_motion_it_had():
    means = np.array([[100.0, 100.0], [140.0, 100.0]])  # held on the face / moving on
    assert flock.continuing_group(means, (120, 100), (5, 0), 3) == 1  # heading right
    assert flock.continuing_group(means, (120, 100), (-5, 0), 3) == 0
