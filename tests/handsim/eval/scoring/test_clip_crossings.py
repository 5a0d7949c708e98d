"""A clip with both hands' landmarks beside its truth is scored for its crossings, as the bench
scores them: a user scoring a real two-hand clip learns whether the tracker kept the target."""

from __future__ import annotations

import csv

import cv2
import numpy as np
import pytest

from handsim.eval.formats.hands_csv import HANDS_HEADER
from handsim.eval.formats.truth_csv import TRUTH_HEADER
from handsim.eval.scoring.clip_score import score_clip

FRAMES = 40
TARGET = (280, 200, 80, 80)  # x, y, w, h: still
HOLD = "user_trackers:HoldStill"  # answers its start box's centre every frame


def _square(x, y, w, h) -> np.ndarray:
    """21 landmarks spread over the box (x, y, w, h)."""
    t = np.linspace(0, 1, 21)
    return np.stack([x + w * t, y + h * (1 - t)], 1)


def _clip(tmp_path, target_path, other_path, hands=True):
    """A frame folder, its truth and (``hands``) its two-hand file: ``target_path(k)`` and
    ``other_path(k)`` give each hand's box at frame k."""
    folder = tmp_path / "clip"
    folder.mkdir()
    frame = np.full((480, 640, 3), 128, np.uint8)
    for k in range(FRAMES):
        cv2.imwrite(str(folder / f"{k:06d}.png"), frame)
    truth = tmp_path / "clip.truth.csv"
    with truth.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(TRUTH_HEADER)
        for k in range(FRAMES):
            x, y, bw, bh = target_path(k)
            w.writerow([k, x + bw / 2, y + bh / 2, x, y, bw, bh, 1])
    if hands:
        with (tmp_path / "clip.hands.csv").open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(HANDS_HEADER)
            for k in range(FRAMES):
                for name, box in (("A", target_path(k)), ("B", other_path(k))):
                    w.writerow([k, name, 1, 1.0, *_square(*box).ravel().round(2)])
    return str(folder), truth


def _passing(k):  # the other hand sweeps across the target from frames 12 to 22
    return (100 + 15 * k, 210, 70, 70)


def test_a_crossing_the_tracker_stays_through_is_held(tmp_path):
    run = score_clip(*_clip(tmp_path, lambda k: TARGET, _passing), HOLD)
    assert (run["crossings"], run["crossings_met"], run["crossings_held"]) == (1, 1, 1)


def test_a_crossing_after_which_the_target_is_gone_from_the_answer_is_not_held(tmp_path):
    # The target moves off after the onset; the tracker's answer stays where it was.
    def target(k):
        return TARGET if k < 14 else (480, 360, 80, 80)

    run = score_clip(*_clip(tmp_path, target, _passing), HOLD)
    assert (run["crossings"], run["crossings_met"], run["crossings_held"]) == (1, 1, 0)


def test_without_the_other_hand_there_are_no_crossings(tmp_path):
    run = score_clip(*_clip(tmp_path, lambda k: TARGET, _passing, hands=False), HOLD)
    assert "crossings" not in run
    assert run["tracked_frames"] == FRAMES


@pytest.mark.parametrize("bad", ["frame,hand\n0,A\n", "not,a,landmark,file\n"])
def test_a_broken_hands_file_is_one_line(tmp_path, bad):
    from handsim.errors import HandsimError

    video, truth = _clip(tmp_path, lambda k: TARGET, _passing)
    (tmp_path / "clip.hands.csv").write_text(bad)
    with pytest.raises(HandsimError, match="clip.hands.csv"):
        score_clip(video, truth, HOLD)
