"""The twin's fits, each on synthetic arrays: the wrist's path, the hand's direction, the finger
curls and size measured as the simulator's own hand shows them, the face's box, the skin."""

from __future__ import annotations

import math

import numpy as np
import pytest

from handsim.eval.twin import fit
from handsim.world.chromaticity import chromaticity, in_skin_locus

NAN = np.nan


def _pose(hand, curl: float, roll_deg: float, length_px: float, wrist=(300.0, 300.0),
          mirror: bool = False) -> np.ndarray:
    """(21, 2) landmarks [px, y down] of the simulator's hand at one curl for all five digits,
    turned to ``roll_deg`` (90: fingers up), ``length_px`` long, optionally mirrored (a left
    hand, or a right one seen from the back)."""
    shape = fit.hand_template(hand.shapes, hand.levels, np.full(5, curl))
    if mirror:
        shape = shape * (1.0, -1.0)
    a = math.radians(roll_deg)
    rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    return np.asarray(wrist) + (shape @ rot) * length_px * (1.0, -1.0)


def test_gaps_are_interpolated_and_held_at_the_ends():
    v = np.array([[NAN], [1.0], [NAN], [3.0], [NAN]])
    assert fit.fill_gaps(v).ravel().tolist() == [1.0, 1.0, 2.0, 3.0, 3.0]
    assert np.isnan(fit.fill_gaps(np.full((3, 2), NAN))).all()


def test_the_wrist_is_landmark_0_else_the_centroid_moved_by_the_last_known_offset():
    lm = np.full((5, 21, 2), NAN)
    lm[1, 0], lm[2, 0] = (100, 200), (110, 200)
    centroid = np.array([[90, 150], [100, 150], [110, 160], [120, 170], [NAN, NAN]], float)
    box = np.full((5, 4), 50.0)
    path = fit.wrist_path(lm, centroid, box)
    assert path[1].tolist() == [100, 200] and path[2].tolist() == [110, 200]
    assert path[3].tolist() == [120, 210]  # frame 2's offset (0, +40) carried on
    assert path[0].tolist() == [90, 200]  # before any landmark: the first offset
    assert path[4].tolist() == [120, 210]  # neither: held


def test_without_landmarks_the_wrist_is_at_the_bottom_of_the_truth_box():
    centroid = np.array([[100.0, 100.0], [NAN, NAN], [120.0, 100.0]])
    box = np.array([[75, 60, 50, 80], [NAN] * 4, [95, 60, 50, 80]], float)
    assert fit.wrist_path(None, centroid, box).tolist() == [[100, 140], [110, 140], [120, 140]]


def test_the_palm_direction_is_counter_clockwise_from_x_with_90_up():
    lm = np.zeros((3, 21, 2))
    lm[:, 9] = [(0, -10), (10, 0), (0, 10)]  # image y points down
    assert np.allclose(fit.palm_roll_deg(lm[:1]), 90) and np.allclose(fit.palm_roll_deg(
        lm[1:2]), 0) and np.allclose(fit.palm_roll_deg(lm[2:]), -90)
    lm = np.zeros((7, 21, 2))
    lm[:, 9] = [(0, -10)] * 3 + [(10, 0)] * 4
    assert np.allclose(fit.palm_roll_deg(lm)[[0, -1]], [90, 0])


def test_a_detector_flipping_the_hand_for_a_frame_is_no_turn():
    lm = np.zeros((6, 21, 2))
    lm[:, 9] = [(0, -10)] * 6
    lm[0, 9] = lm[3, 9] = (0, 10)  # the hand found upside down, entering and once later
    assert np.allclose(fit.palm_roll_deg(lm), 90)


def test_a_palm_turning_past_180_deg_is_interpolated_the_short_way():
    lm = np.full((6, 21, 2), NAN)
    for k, deg in ((0, 150), (1, 160), (2, 170), (4, -170), (5, -160)):
        a = math.radians(deg)
        lm[k] = 0.0
        lm[k, 9] = (10 * math.cos(a), -10 * math.sin(a))
    roll = fit.palm_roll_deg(lm)
    assert np.allclose(roll, [150, 160, 170, 180, 190, 200], atol=1e-6)
    assert fit.palm_roll_deg(np.full((4, 21, 2), NAN)) is None


@pytest.mark.parametrize("curl", [0.0, 0.3, 0.6, 1.0])
@pytest.mark.parametrize("mirror", [False, True])
def test_the_curls_invert_the_simulators_own_hand(hand, curl, mirror):
    lm = np.stack([_pose(hand, curl, roll, 150.0, mirror=mirror) for roll in (90, 20, -130)])
    got = fit.curls(fit.finger_measures(lm), hand.levels, hand.measures)
    assert np.allclose(got, curl, atol=0.02), got


def test_curls_beyond_the_simulators_range_are_held_at_its_ends(hand):
    measures = np.array([[2.0] * 5, [-2.0] * 5, [NAN] * 5])
    assert fit.curls(measures, hand.levels, hand.measures).tolist() == [[0.0] * 5, [1.0] * 5,
                                                                         [1.0] * 5]


@pytest.mark.parametrize("roll", [90.0, 10.0, -100.0, 175.0])
def test_the_hand_is_turned_to_lie_over_the_real_one(hand, roll):
    lm = _pose(hand, 0.4, roll, 120.0)[None]
    got = fit.hand_roll_deg(lm, np.full((1, 5), 0.4), hand.shapes, hand.levels)
    assert abs((got[0] - roll + 180) % 360 - 180) < 0.5


def test_a_hand_seen_edge_on_is_turned_toward_its_fingers(hand):
    """Fingers bent across the palm's axis in the picture (a hand seen from the side): the
    simulator's hand, whose fingers curl toward the camera only, is turned toward them."""
    lm = _pose(hand, 0.0, 90.0, 120.0)
    for first in (5, 9, 13, 17):  # each finger turned 60 deg clockwise about its MCP
        a = math.radians(-60)
        rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
        lm[first + 1:first + 4] = lm[first] + (lm[first + 1:first + 4] - lm[first]) @ rot
    palm = fit.palm_roll_deg(lm[None])[0]
    whole = fit.hand_roll_deg(lm[None], np.zeros((1, 5)), hand.shapes, hand.levels)[0]
    tips = np.degrees(np.arctan2(-(lm[[8, 12, 16, 20], 1] - lm[0, 1]),
                                 lm[[8, 12, 16, 20], 0] - lm[0, 0])).mean()
    assert abs(palm - 90) < 1 and 5 < abs(whole - 90) < abs(tips - 90), (whole, tips)
    assert (whole - 90) * (tips - 90) > 0  # toward the fingers


def test_the_hand_length_is_read_from_the_palm_whatever_the_posture(hand):
    for curl in (0.0, 1.0):
        lm = np.stack([_pose(hand, curl, r, 200.0) for r in (90, 45)])
        assert abs(fit.hand_length_px(lm, hand.hand_per_palm, hand.span_per_palm) - 200) < 1


def test_a_palm_tilted_away_keeps_its_length_through_its_width(hand):
    lm = _pose(hand, 0.0, 90.0, 200.0)
    lm[:, 1] = lm[0, 1] + 0.6 * (lm[:, 1] - lm[0, 1])  # seen foreshortened along the palm
    assert abs(fit.hand_length_px(lm[None], hand.hand_per_palm, hand.span_per_palm) - 200) < 2
    assert fit.hand_length_px(np.full((2, 21, 2), NAN), 2.0, 0.7) is None


def test_the_face_box_ignores_faces_under_the_hand_and_stray_hits():
    face = [200.0, 80.0, 100.0, 100.0]
    found = np.array([face, face, [205, 82, 98, 98], [500, 300, 60, 60], [210, 90, 90, 90],
                      [NAN] * 4])
    hand = np.array([[NAN] * 4, [NAN] * 4, [NAN] * 4, [NAN] * 4, [200, 80, 90, 90], [NAN] * 4])
    got = fit.face_box(found, hand, 5.0)
    assert np.allclose(got, face, atol=5), got


def test_a_face_found_in_few_searches_is_no_face():
    found = np.full((10, 4), NAN)
    found[3] = [200, 80, 100, 100]
    assert fit.face_box(found, np.full((10, 4), NAN), 5.0) is None


@pytest.mark.parametrize("rgb", [(250, 100, 60), (90, 110, 130), (40, 20, 10), (200, 150, 125)])
def test_a_colour_is_moved_onto_the_skin_locus_keeping_its_brightness(rgb):
    out = fit.onto_skin_locus(np.array(rgb, float))
    assert in_skin_locus(np.array(out)) and max(out) <= 255
    if in_skin_locus(np.array(rgb)) and sum(rgb) > 100:
        assert np.abs(chromaticity(np.array(out)) - chromaticity(np.array(rgb))).max() < 0.01
    assert abs(sum(out) - sum(rgb)) <= 0.35 * sum(rgb)
