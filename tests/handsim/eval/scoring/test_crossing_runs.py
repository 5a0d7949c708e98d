"""A run's crossing counts: from its on-target frames, and through the bench's lockstep."""

from __future__ import annotations

import numpy as np

from handsim.eval.scoring import score
from handsim.eval.scoring.sequence import run_sequence

TARGET = (100, 100, 40, 40)


def _run(on_hand, other_x, failed_at=None, other=True):
    """score_run on ``len(on_hand)`` frames of a still target; the other hand at ``other_x``
    (40 x 40 at y = 100 beside the target, or over it at 90)."""
    n = len(on_hand)
    truth = np.tile([120.0, 120.0], (n, 1))
    boxes = np.tile(TARGET, (n, 1))
    others = np.array([(x, 100, 40, 40) for x in other_x]) if other else None
    return score.score_run(start=0, centroids=truth, on_hand=np.array(on_hand, bool),
                           lost=np.zeros(n, bool), truth_centroids=truth, visible=np.ones(n),
                           over_face=np.zeros(n, bool), speed=np.zeros(n),
                           posture=["open"] * n, light=np.ones(n), seconds=0.01,
                           failed_at=failed_at, hand_boxes=boxes, other_boxes=others)


def test_a_run_counts_the_crossings_it_met_and_held():
    # Crossings at 2 and 16 (judged at 12 and 26); off the target at 12, on it at 16 and 26.
    x = [0] * 2 + [90] * 3 + [0] * 11 + [90] * 3 + [0] * 11
    on = np.ones(30, bool)
    on[12] = False
    r = _run(on, x)
    assert (r["crossings"], r["crossings_met"], r["crossings_held"]) == (2, 2, 1)
    assert r["tracked_frames"] == 12  # the crossing counts change nothing else


def test_a_failed_run_met_every_crossing_and_held_none():
    x = [0] * 2 + [90] * 3 + [0] * 25
    r = _run(np.ones(30, bool), x, failed_at=1)
    assert (r["crossings"], r["crossings_met"], r["crossings_held"]) == (1, 1, 0)


def test_a_run_without_a_crossing_has_no_crossing_keys():
    plain = _run(np.ones(30, bool), [0] * 30, other=False)
    apart = _run(np.ones(30, bool), [0] * 30)
    assert apart == plain
    assert not set(score.CROSSING_KEYS) & set(plain)


def test_the_bench_counts_crossings_from_the_envs_other_hand(short, crossing_env):
    crossing_env(over=range(12, 17))  # one crossing, onset 12, judged at 22
    runs = {r["tracker"]: r for r in run_sequence(
        short(frames=40), ["guided", "user_trackers:NeverAnswers", "user_trackers:Crashes"])}
    kept, blind, crashed = (runs[t] for t in ("guided", "user_trackers:NeverAnswers",
                                              "user_trackers:Crashes"))
    assert kept["start"] < 12 and kept["lost_at"] is None
    counts = {t: tuple(r[k] for k in score.CROSSING_KEYS) for t, r in runs.items()}
    assert counts == {"guided": (1, 1, 1), "user_trackers:NeverAnswers": (1, 0, 0),
                      "user_trackers:Crashes": (1, 1, 0)}
    assert blind["lost_at"] is not None and crashed["failed"]
    for r in runs.values():
        for c in ("hull", "mask"):
            assert {k: r["criteria"][c][k] for k in score.CROSSING_KEYS} == \
                dict(zip(score.CROSSING_KEYS, counts[r["tracker"]], strict=True))


def test_a_hand_hidden_in_the_crossing_is_one_crossing(short, crossing_env):
    crossing_env(over=range(12, 17), hidden=frozenset({14, 15}))
    r = run_sequence(short(frames=40), ["guided"])[0]
    assert (r["crossings"], r["crossings_met"], r["crossings_held"]) == (1, 1, 1)


def test_an_env_without_the_other_hand_adds_no_key(short):
    r = run_sequence(short(frames=20), ["guided"])[0]
    assert not set(score.CROSSING_KEYS) & set(r) and not set(score.CROSSING_KEYS) & set(
        r["criteria"]["hull"])
