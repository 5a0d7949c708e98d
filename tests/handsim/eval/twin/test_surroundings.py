"""A twin's surroundings: bare forearms read as short sleeves, a plain backdrop as a plain wall."""

from __future__ import annotations

import cv2
import numpy as np

from handsim.eval.twin import surroundings as su

SKIN, SLEEVE, WALL = (180, 120, 95), (40, 60, 140), (70, 160, 125)


def _hand_landmarks() -> np.ndarray:
    """(21, 2) landmarks of an upright hand, wrist at (320, 300), knuckles 80 px above."""
    lm = np.zeros((21, 2))
    lm[0] = (320, 300)
    for i, x in zip((5, 9, 13, 17), (290, 310, 330, 350), strict=True):
        lm[i] = (x, 220)
    lm[1:5] = (280, 260)
    for f, x in zip(((6, 7, 8), (10, 11, 12), (14, 15, 16), (18, 19, 20)),
                    (290, 310, 330, 350), strict=True):
        lm[list(f)] = (x, 180)
    return lm


def _frame(forearm_rgb, angle_deg: float = 0.0) -> np.ndarray:
    img = np.full((480, 640, 3), WALL, np.uint8)
    cv2.rectangle(img, (285, 215), (355, 300), SKIN, -1)  # the palm
    a = np.radians(90 + angle_deg)  # down from the wrist, turned
    end = (int(320 + 200 * np.cos(a)), int(300 + 200 * np.sin(a)))
    cv2.line(img, (320, 300), end, forearm_rgb, 40)
    return img


def test_a_bare_forearm_is_a_short_sleeve_and_a_covered_one_long():
    lm = np.stack([_hand_landmarks()] * 5)
    assert su.sleeve_length([_frame(SKIN)] * 5, lm) == su.SLEEVE_BARE
    assert su.sleeve_length([_frame(SLEEVE)] * 5, lm) == 1.0


def test_a_bent_wrist_still_finds_the_bare_forearm():
    lm = np.stack([_hand_landmarks()] * 3)
    assert su.sleeve_length([_frame(SKIN, angle_deg=60)] * 3, lm) == su.SLEEVE_BARE


def test_skin_is_judged_against_the_palm_under_a_coloured_light():
    tint = np.array([0.6, 0.8, 1.3])  # a bluish room: skin leaves the skin locus
    frame = np.clip(_frame(SKIN) * tint, 0, 255).astype(np.uint8)
    lm = _hand_landmarks()
    assert su.forearm_share(frame, lm) == su.forearm_share(_frame(SKIN), lm) > su.BARE_SHARE


def test_without_landmarks_the_sleeves_are_not_measured():
    assert su.sleeve_length([_frame(SKIN)], None) is None


def test_a_plain_backdrop_is_a_plain_wall_of_its_colour():
    frames = [_frame(SKIN)] * 4
    boxes = np.tile([285.0, 180.0, 70.0, 120.0], (4, 1))
    out = su.backdrop(frames, boxes, None, None)
    assert out["background"] == "plain"
    assert np.abs(np.subtract(out["wall_rgb"], WALL)).max() <= 1


def test_a_furnished_room_stays_the_drawn_office():
    rng = np.random.default_rng(0)
    frames = []
    for _ in range(4):
        img = _frame(SKIN)
        for _ in range(60):  # shelves, books, notices: edges everywhere around the user
            x, y = int(rng.integers(0, 600)), int(rng.integers(0, 440))
            cv2.rectangle(img, (x, y), (x + 30, y + 30), tuple(int(v) for v in
                                                           rng.integers(0, 255, 3)), 2)
        frames.append(img)
    assert su.backdrop(frames, np.tile([285.0, 180.0, 70.0, 120.0], (4, 1)), None, None) == {}
