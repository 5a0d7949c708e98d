"""Two-hand landmark files: rows A (the user's right hand) then B, as the real clips' are."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handsim.eval.formats.hands_csv import HANDS_HEADER, hands_path, hands_rows


def _info(target_x: float, other_x: float, other_seen: float = 1.0) -> dict:
    kp = np.stack([np.linspace(0, 20, 21), np.linspace(0, 40, 21)], 1)
    return {"hand_keypoints": kp + (target_x, 100), "hand_visible_fraction": 1.0,
            "hand_keypoints_visible": np.ones(21, bool),
            "other_hand_keypoints": kp + (other_x, 100),
            "other_hand_visible_fraction": other_seen,
            "other_hand_keypoints_visible": np.arange(21) < 21 * other_seen}


def test_a_is_the_right_hand_whichever_hand_is_the_target():
    right = hands_rows(7, _info(100, 400), "right")
    assert [r[:3] for r in right] == [["7", "A", "1"], ["7", "B", "1"]]
    assert float(right[0][4]) == 100.0 and float(right[1][4]) == 400.0
    left = hands_rows(7, _info(400, 100), "left")  # the target is the left hand, on the right
    assert float(left[0][4]) == 100.0 and float(left[1][4]) == 400.0
    assert all(len(r) == len(HANDS_HEADER) for r in right + left)


def test_a_hand_mostly_out_of_view_is_not_detected_and_has_empty_fields():
    for seen in (0.0, 0.4):  # a detector finds no hand with less than half of it in view
        a, b = hands_rows(0, _info(100, 400, other_seen=seen), "right")
        assert b[2] == "0" and set(b[3:]) == {""} and a[2] == "1"
    assert hands_rows(0, _info(100, 400, other_seen=0.6), "right")[1][2] == "1"


def test_the_hands_file_goes_beside_the_truth():
    assert hands_path(Path("out/clip.truth.csv")) == Path("out/clip.hands.csv")
    assert hands_path(Path("out/clip.csv")) == Path("out/clip.hands.csv")
