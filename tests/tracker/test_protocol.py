"""The tracker protocol is checked where an answer is taken, naming the tracker; a user's
tracker sees frames it cannot write through to anyone else."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

import tracker
from handsim.errors import HandsimError
from tracker.api import ProtocolError, TrackResult, as_result

EMPTY = (np.zeros((0, 2), np.float32), np.zeros(0, np.int8))
GOOD = {"centroid": (10.0, 20.0), "box": (5.0, 15.0, 10.0, 10.0), "points": EMPTY[0],
        "groups": EMPTY[1], "lost": False}


@pytest.mark.parametrize("fields, message", [
    ({"centroid": (math.nan, 1.0)}, "must be finite unless lost is True"),
    ({"centroid": (1.0, -math.inf)}, "must be finite unless lost is True"),
    ({"box": (0.0, 0.0, math.nan, 4.0)}, "must be finite unless lost is True"),
    ({"centroid": (1.0, 2.0, 3.0)}, "centroid must be two numbers"),
    ({"centroid": ("1", "2")}, "centroid must be two numbers"),
    ({"box": (1.0, 2.0)}, "box must be four numbers"),
    ({"lost": "no"}, "lost must be True or False, got 'no'"),
    ({"lost": 0}, "lost must be True or False, got 0"),
    ({"points": np.zeros((3, 3), np.float32)}, "points must be a numeric array of shape (N, 2)"),
    ({"points": [[1.0, 2.0]]}, "points must be a numeric array of shape (N, 2)"),
    ({"groups": np.zeros(2, np.int8)}, "groups must be an integer array of shape (0,)"),
])
def test_a_bad_track_result_is_refused_naming_the_tracker_and_the_field(fields, message):
    with pytest.raises(ProtocolError) as got:  # as a user's tracker's answer is taken
        as_result(TrackResult(**{**GOOD, **fields}), "mine")
    assert str(got.value).startswith("tracker mine: ") and message in str(got.value)


def test_good_results_pass_and_a_lost_one_may_have_no_position():
    from tracker.api import check_result

    r = TrackResult(**GOOD)
    assert check_result("mine", r) is r
    lost = TrackResult((math.nan, math.nan), (math.nan,) * 4, *EMPTY, True)
    assert check_result("mine", lost) is lost
    with pytest.raises(ProtocolError, match="tracker mine: must return a TrackResult"):
        check_result("mine", (1.0, 2.0))


def test_a_plain_tracker_returning_a_bad_track_result_is_refused_at_update(synthetic):
    frame, mask = synthetic.frame(200, 240)
    t = tracker.make("user_trackers:Answers", lost="no")
    t.init(frame, synthetic.box(mask))
    with pytest.raises(ProtocolError, match="tracker user_trackers:Answers: .*lost must be"):
        t.update(frame)


def test_a_user_tracker_that_makes_its_frame_writeable_changes_only_its_own_copy(synthetic):
    frame, mask = synthetic.frame(200, 240)
    shown = frame.copy()
    t = tracker.make("user_trackers:Drawer")
    t.init(frame, synthetic.box(mask))
    t.update(frame)  # paints a square into the frame it is given, made writeable
    assert np.array_equal(frame, shown)


def test_writing_into_an_observation_leaves_the_environments_frames_as_they_were(short):
    from handsim.env import HandTrackingEnv

    frames = []
    for scribble in (False, True):
        env = HandTrackingEnv(short(frames=8))
        obs, _ = env.reset(seed=1)
        got = [obs.copy()]
        for _ in range(6):
            if scribble:
                obs[:] = 255
            obs = env.step(np.zeros(2, np.float32))[0]
            got.append(obs.copy())
        frames.append(got)
    assert all(np.array_equal(a, b) for a, b in zip(*frames, strict=True))


@pytest.fixture
def clip(tmp_path):
    """Eight 64x48 frames and their OTB truth: a box at (20, 14) of 16x12 px throughout."""
    folder = tmp_path / "frames"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for k in range(8):
        cv2.imwrite(str(folder / f"{k:03d}.png"), rng.integers(0, 255, (48, 64, 3), np.uint8))
    truth = tmp_path / "groundtruth_rect.txt"
    truth.write_text("20,14,16,12\n" * 8)
    return folder, truth


@pytest.mark.parametrize("fields, message", [
    ({"lost": "no"}, "lost must be True or False"),
    ({"centroid": (math.nan, 3.0)}, "must be finite unless lost"),
])
def test_track_refuses_a_bad_answer_naming_the_tracker(clip, tmp_path, fields, message):
    from tracker.live.loop import track

    with pytest.raises(ProtocolError, match=f"tracker user_trackers:Answers: .*{message}"):
        track(str(clip[0]), tmp_path / "t.csv", "user_trackers:Answers", (20, 14, 16, 12),
              params=fields, announce=lambda line: None)


@pytest.mark.parametrize("fields, message", [
    ({"lost": "no"}, "lost must be True or False"),
    ({"centroid": (math.inf, 3.0)}, "must be finite unless lost"),
])
def test_score_refuses_a_bad_answer_in_one_line_naming_the_tracker(clip, fields, message):
    from handsim.eval.scoring.clip_score import score_clip

    with pytest.raises(HandsimError, match=f"^tracker user_trackers:Answers: .*{message}"):
        score_clip(str(clip[0]), clip[1], "user_trackers:Answers", params=fields)
