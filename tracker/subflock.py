"""k sub-flocks: the flock cut where its features diverge, and the rule that picks the hand's.

HTFOA (eq. 11-13) splits a flock into two sub-flocks and waits xi_t frames to see which one
moved. The paper's conclusion asks for more than two; here a flock is cut into as many groups as
its features form: single-linkage clusters of the (N, N) distance matrix ``D`` with a link
length (two features closer than it are in one group, and so, transitively, are their chains).
A straggler group on the face, the hair or the background is then a group of its own, and the
output is the hand group's median: no group of stragglers can drag it off the hand, as they drag
the mean of a whole flock.

Pure functions on (N, 2) float arrays [px]; ``D`` comes from :func:`tracker.flock.distances`.
"""

from __future__ import annotations

import numpy as np


def clusters(D: np.ndarray, link: float) -> np.ndarray:
    """(N,) int labels 0..k-1 of the single-linkage clusters of ``D`` at ``link`` [px].

    Labels are numbered by decreasing size (ties: by first member), so 0 is the largest group.
    The adjacency's transitive closure by repeated squaring (log2 N matrix products at most):
    each feature's group is then named by its first member.
    """
    n = D.shape[0]
    if n == 0:
        return np.zeros(0, np.intp)
    adjacent = D <= link
    np.fill_diagonal(adjacent, True)  # reflexive: squaring only adds, so a fixed count is done
    reach, count = adjacent.astype(np.float32), np.count_nonzero(adjacent)
    while True:
        reach = (reach @ reach > 0).astype(np.float32)
        wider = np.count_nonzero(reach)
        if wider == count:
            break
        count = wider
    labels = np.argmax(reach, axis=1)  # each group named by its first member
    by_root = np.bincount(labels, minlength=n)
    roots = np.flatnonzero(by_root)
    order = roots[np.lexsort((roots, -by_root[roots]))]  # largest first, then by first member
    rank = np.empty(n, np.intp)
    rank[order] = np.arange(len(order))
    return rank[labels]


def group_centres(points: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """(k, 2) coordinate-wise median of each group (robust to its own stragglers), all groups
    at once: each coordinate sorted within its group, the middle one (or two) read off."""
    if not len(labels):
        return np.zeros((0, 2))
    counts = np.bincount(labels)
    start = np.r_[0, np.cumsum(counts)[:-1]]
    lo, hi = start + (counts - 1) // 2, start + counts // 2
    out = np.empty((len(counts), 2))
    for axis in (0, 1):
        v = np.asarray(points, np.float64)[np.lexsort((points[:, axis], labels)), axis]
        out[:, axis] = (v[lo] + v[hi]) / 2
    return out


def group_scores(sizes: np.ndarray, likelihood: np.ndarray, centres: np.ndarray,
                 predicted: np.ndarray, gate: float) -> np.ndarray:
    """(k,) how much each group looks like the tracked hand.

    A group's features count in proportion to how hand-like their pixels are (``likelihood``:
    the mean colour-and-motion likelihood at its features, in [0, 1]); a group far from where
    the hand is expected (``predicted``: the last output moved by its velocity) is discounted
    by a Gaussian of width ``gate`` [px]. Size alone would hand the track to the face whenever
    the face holds more features; likelihood alone to a second hand passing by.
    """
    d2 = ((np.asarray(centres, float) - np.asarray(predicted, float)) ** 2).sum(axis=1)
    return np.asarray(sizes, float) * np.asarray(likelihood, float) * np.exp(-d2 / (2 * gate**2))


def hand_group(scores: np.ndarray) -> int:
    """The group with the best score (the first on ties, i.e. the larger)."""
    return int(np.argmax(scores))


def strays_of(labels: np.ndarray, hand: int, centres: np.ndarray, keep_within: float
              ) -> np.ndarray:
    """(N,) bool: features to re-seed on the hand, those of other groups whose centre lies
    further than ``keep_within`` [px] from the hand group's. A small group just beside the hand
    (a finger's features, cut off by a gap) stays: it is part of the hand."""
    d = np.hypot(*(centres - centres[hand]).T)
    far_groups = np.flatnonzero(d > keep_within)
    return np.isin(labels, far_groups)


def stuck(moved: np.ndarray, velocity: np.ndarray, fast: float) -> bool:
    """The hand group moved (``moved``, (2,) px) less than a quarter of the output's
    ``velocity`` (px/frame) while that is faster than ``fast``: its features were caught by
    something still as the hand went on (HTFOA's obstacle, eq. 11)."""
    speed = float(np.hypot(*velocity))
    return speed > fast and float(np.hypot(*moved)) < speed / 4
