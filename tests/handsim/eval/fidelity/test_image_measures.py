"""Measures of a picture's region: colour, motion blur along the motion, fine grain."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from handsim.eval.fidelity import image_measures as im


def test_blur_grows_with_the_smear_along_the_motion_only():
    rng = np.random.default_rng(0)
    noise = cv2.GaussianBlur(rng.normal(0, 40, (200, 200)).astype(np.float32), (0, 0), 1.0)
    tex = np.clip(128 + noise, 0, 255).astype(np.uint8)
    along = [im.blur_length(cv2.blur(tex, (n, 1))[20:-20, 20:-20], np.array([1.0, 0.0]))
             for n in (1, 5, 9, 15)]
    assert along[0] < 0.2 and np.all(np.diff(along) > 1)
    assert im.blur_length(cv2.blur(tex, (9, 1))[20:-20, 20:-20], np.array([0.0, 1.0])) < 0.1


def test_chromaticity_of_a_skin_patch():
    r, g, spread = im.chroma(np.full((10, 10, 3), (200, 150, 100), np.uint8))
    assert (round(r, 3), round(g, 3)) == (0.444, 0.333) and spread == pytest.approx(0)


def test_grain_reads_pores_and_not_a_regions_edges():
    rng = np.random.default_rng(4)
    smooth = np.full((60, 80), 170, np.uint8)
    smooth[:, 40:] = 120  # a finger's outline across a smooth patch
    pores = np.clip(smooth + rng.normal(0, 4, smooth.shape), 0, 255).astype(np.uint8)
    assert im.grain(smooth) < 0.1
    assert 1.5 < im.grain(pores) < 4  # a 1.5 px blur keeps most of independent 4 DN grain
