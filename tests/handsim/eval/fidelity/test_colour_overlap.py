"""hs_overlap: how alike the hand's and the face's hue-saturation histograms are."""

from __future__ import annotations

import cv2
import numpy as np

from handsim.eval.fidelity import meter as fd
from handsim.eval.fidelity.colour_overlap import hs_histogram, hs_overlap

HAND, FACE = np.array([60, 200, 120, 120], float), np.array([400, 100, 140, 160], float)


def _hsv_patch(hue: int, sat: int, val: int, noise: float, rng) -> np.ndarray:
    """A (480, 640) RGB frame of one HSV colour with Gaussian noise [DN] on each channel."""
    hsv = np.empty((480, 640, 3), np.uint8)
    hsv[...] = (hue, sat, val)
    rgb = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB).astype(np.float64)
    return np.clip(rgb + rng.normal(0, noise, rgb.shape), 0, 255).astype(np.uint8)


def _two_colours(hand_hsv, face_hsv, noise=2.0, seed=0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    frame = _hsv_patch(*hand_hsv, noise, rng)
    x, y, w, h = FACE.astype(int)
    frame[y:y + h, x:x + w] = _hsv_patch(*face_hsv, noise, rng)[y:y + h, x:x + w]
    return frame


def test_the_same_skin_on_hand_and_face_overlaps_fully():
    assert hs_overlap(_two_colours((10, 120, 180), (10, 120, 180)), HAND, FACE) > 0.95


def test_disjoint_hues_do_not_overlap():
    assert hs_overlap(_two_colours((10, 120, 180), (100, 120, 180)), HAND, FACE) < 0.02


def test_dim_noisy_light_brings_two_skins_together():
    # Two skins 8 hue units apart (about a bin and a half): bright and clean they overlap in
    # part; dim and noisy (the same colours at a quarter of the value, more noise) their hues
    # spread over each other's bins.
    bright = hs_overlap(_two_colours((6, 130, 200), (14, 130, 200), noise=1.0), HAND, FACE)
    dim = hs_overlap(_two_colours((6, 130, 60), (14, 130, 60), noise=6.0), HAND, FACE)
    assert bright < 0.5 < dim


def test_pixels_without_hue_give_no_sample():
    grey = _two_colours((10, 5, 180), (10, 5, 180))  # saturation under the floor
    assert np.isnan(hs_overlap(grey, HAND, FACE))
    assert np.isnan(hs_overlap(_two_colours((10, 120, 180), (10, 120, 180)), HAND, None))
    assert hs_histogram(np.zeros((4, 4, 3), np.uint8) + 200) is None


def test_the_hand_s_own_pixels_do_not_count_as_the_face_s():
    # The face box is all background but where the hand's box reaches into it (a third of
    # the face's inner half): the face's histogram is the background's, not the hand's.
    frame = _two_colours((100, 120, 180), (100, 120, 180))
    hand = np.array([340, 90, 120, 120], float)
    x, y, w, h = hand.astype(int)
    frame[y:y + h, x:x + w] = _hsv_patch(10, 120, 180, 2.0, np.random.default_rng(1))[
        y:y + h, x:x + w]
    assert hs_overlap(frame, hand, FACE) < 0.02


def test_the_meter_samples_it_only_with_the_hand_away_from_the_face():
    frame = _two_colours((10, 120, 180), (10, 120, 180))
    away = fd.measure([(frame, HAND, FACE)] * 3)
    over = fd.measure([(frame, FACE + (10, 10, -20, -20), FACE)] * 3)
    assert len(away["hs_overlap"]) == 3 and min(away["hs_overlap"]) > 0.95
    assert "hs_overlap" not in over
