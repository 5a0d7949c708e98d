"""VOT's reset protocol beside each run: it changes none of the paper's figures, and a user's
second instance that fails ends the protocol only."""

from __future__ import annotations

import pytest
import user_trackers

import tracker
from handsim.eval.scoring import resets
from handsim.eval.scoring.sequence import run_sequence

VOT_KEYS = ("vot_failures", "vot_frames", "vot_failure_rate", "vot_accuracy",
            "vot_accuracy_frames")


def _without(run: dict, *keys: str) -> dict:
    return {k: v for k, v in run.items() if k not in ("ms_per_frame", *keys)}


def test_the_protocol_changes_none_of_a_runs_own_figures(short):
    s = short("quick/101", frames=50)
    names = [*tracker.names(), "user_trackers:Drifts"]
    beside = run_sequence(s, names)
    alone = run_sequence(s, names, vot=False)
    for a, b in zip(beside, alone, strict=True):
        assert all(k not in b for k in VOT_KEYS)
        assert _without(a, *VOT_KEYS) == _without(b), a["tracker"]
    drifts = next(r for r in beside if r["tracker"] == "user_trackers:Drifts")
    assert drifts["vot_failures"] >= 2  # the protocol really ran a second instance here


def test_a_second_instance_that_cannot_be_made_ends_the_protocol_only(short, monkeypatch):
    monkeypatch.setattr(user_trackers.OnlyOnce, "made", 0)
    s = short("quick/101", frames=50)
    run = run_sequence(s, ["user_trackers:OnlyOnce"])[0]
    monkeypatch.setattr(user_trackers.OnlyOnce, "made", 0)
    alone = run_sequence(s, ["user_trackers:OnlyOnce"], vot=False)[0]
    assert "failed" not in run and "only one instance" in run["vot_failed"]
    assert "second instance" in run["vot_failed"]
    assert _without(run, *VOT_KEYS, "vot_failed") == _without(alone)
    # After its first failure it scores as a tracker that never answers: it fails whenever due.
    assert run["vot_failures"] > 1 and run["vot_accuracy_frames"] > 0


@pytest.mark.parametrize("first", [3, 10])
def test_a_log_continued_as_never_answering_fails_when_due(first):
    import numpy as np

    log = resets.ResetLog(20)
    log.init(0)
    for k in range(1, first):
        log.codes[k] = resets.TRACKED
    resets.never_answers(log, first, np.ones(20, bool), np.ones(20, bool))
    assert log.codes[first] == resets.FAILURE
    assert log.codes[first + resets.SKIP_FRAMES] == resets.INIT
