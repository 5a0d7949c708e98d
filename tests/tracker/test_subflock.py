"""k sub-flocks: clustering, the hand group's choice, strays, the stuck test."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.sparse.csgraph import connected_components

from tracker import flock, subflock


def _blob(centre, n, spread, seed):
    return np.random.default_rng(seed).normal(centre, spread, (n, 2))


def test_clusters_cut_where_features_are_further_apart_than_the_link():
    hand, face, hair = _blob((100, 100), 20, 4, 0), _blob((200, 100), 12, 4, 1), \
        _blob((100, 250), 5, 3, 2)
    pts = np.concatenate([face, hand, hair])
    labels = subflock.clusters(flock.distances(pts), link=20)
    # Three groups, numbered by size: the hand 0, the face 1, the hair 2.
    assert list(labels[12:32]) == [0] * 20
    assert list(labels[:12]) == [1] * 12 and list(labels[32:]) == [2] * 5


def test_a_chain_of_close_features_is_one_group():
    chain = np.stack([np.arange(0, 100, 9.0), np.zeros(12)], axis=1)  # 9 px steps
    assert set(subflock.clusters(flock.distances(chain), link=10)) == {0}
    assert len(set(subflock.clusters(flock.distances(chain), link=8))) == 12


@pytest.mark.parametrize("seed", range(20))
def test_clusters_are_the_connected_components_of_the_link_graph(seed):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 200, (int(rng.integers(1, 60)), 2))
    D = flock.distances(pts)
    n, components = connected_components(D <= 25, directed=False)
    labels = subflock.clusters(D, link=25)
    # The same partition, and groups numbered by decreasing size.
    assert len(set(labels)) == n
    assert all(len(set(components[labels == k])) == 1 for k in range(n))
    assert list(np.bincount(labels)) == sorted(np.bincount(labels), reverse=True)


def test_the_hand_group_is_not_the_larger_group_on_a_still_face_far_from_the_prediction():
    centres = np.array([[300.0, 200.0], [220.0, 200.0]])  # face (30 features), hand (20)
    scores = subflock.group_scores([30, 20], [0.3, 0.6], centres, predicted=(225, 200), gate=60)
    assert subflock.hand_group(scores) == 1
    # Alike in likelihood and place, the larger group wins.
    scores = subflock.group_scores([30, 20], [0.5, 0.5], centres, predicted=(260, 200), gate=60)
    assert subflock.hand_group(scores) == 0


def test_group_centres_are_medians_a_straggler_does_not_move():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [100.0, 0.0]])
    assert subflock.group_centres(pts, np.zeros(4, int)).tolist() == [[1.5, 0.0]]


def test_far_groups_are_strays_a_finger_beside_the_hand_is_not():
    labels = np.array([0, 0, 0, 1, 1, 2])
    centres = np.array([[100.0, 100.0], [130.0, 100.0], [300.0, 100.0]])
    strays = subflock.strays_of(labels, hand=0, centres=centres, keep_within=50)
    assert strays.tolist() == [False, False, False, False, False, True]


def test_stuck_is_a_flock_that_stopped_while_the_hand_moved_fast():
    assert subflock.stuck(np.array([2.0, 0.0]), np.array([40.0, 0.0]), fast=20)
    assert not subflock.stuck(np.array([35.0, 0.0]), np.array([40.0, 0.0]), fast=20)
    assert not subflock.stuck(np.array([0.0, 0.0]), np.array([5.0, 0.0]), fast=20)  # slow hand
