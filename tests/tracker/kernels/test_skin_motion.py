"""MSEPF's compiled likelihood pass against the OpenCV and numpy chain it replaces, bit for bit."""

from __future__ import annotations

import sys

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tracker
from tracker import colour, kernels, likelihood
from tracker.kernels import skin_motion


def _chain(rgb, gray, prev, model, threshold, floor, radius):
    """The published steps: back-projection, skin x motion, moment integrals."""
    skin = model.backproject(rgb).astype(np.float32) / 255.0
    spread = np.ones((2 * radius + 1, 2 * radius + 1), np.uint8)
    L = likelihood.skin_motion(skin, gray, prev, threshold, floor, spread)
    return likelihood.moment_integrals(L)


def _scene(rng, h, w):
    """A skin-coloured blob moved a few pixels between two frames, over noise."""
    prev_rgb = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    rgb = prev_rgb.copy()
    cy, cx = h // 2, w // 2
    blob = np.s_[max(cy - h // 4, 0):cy + h // 4 + 1, max(cx - w // 4, 0):cx + w // 4 + 1]
    rgb[blob] = rng.integers(0, 12, rgb[blob].shape) + np.array([200, 140, 110], np.uint8)
    rgb[::5] = prev_rgb[::5]  # rows left still: motion in stripes, so the dilation matters
    grey = [cv2.cvtColor(im, cv2.COLOR_RGB2GRAY) for im in (rgb, prev_rgb)]
    return rgb, grey[0], grey[1]


def _model(rng):
    return colour.HueSatModel((rng.random(colour.HS_BINS) * 300 - 20).astype(np.float32))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31), h=st.integers(1, 60), w=st.integers(1, 60),
       radius=st.integers(0, 3), floor=st.sampled_from([0.0, 0.25, 0.5, 0.37, 1.0]),
       threshold=st.sampled_from([0.0, 12.0, 12.5, 40.0]))
def test_the_compiled_pass_gives_the_chains_integrals_bit_for_bit(seed, h, w, radius, floor,
                                                                  threshold):
    rng = np.random.default_rng(seed)
    rgb, gray, prev = _scene(rng, h, w)
    model = _model(rng)
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    got = skin_motion.moments(hsv, gray, prev, skin_motion.skin_table(model), threshold, floor,
                              radius)
    want = _chain(rgb, gray, prev, model, threshold, floor, radius)
    assert got.dtype == want.dtype and got.shape == want.shape
    assert np.array_equal(got, want)


def test_the_table_is_the_back_projection_of_every_hue_and_saturation():
    rng = np.random.default_rng(3)
    model = _model(rng)
    h, s = np.meshgrid(np.arange(256, dtype=np.uint8), np.arange(256, dtype=np.uint8),
                       indexing="ij")
    for value in (colour.HS_MIN_VAL - 1, colour.HS_MIN_VAL, 255):
        hsv = np.ascontiguousarray(np.stack([h, s, np.full_like(h, value)], -1))
        bp = cv2.calcBackProject([hsv], [0, 1], model.hist, [0, 180, 0, 256], 1)
        valid = cv2.inRange(hsv, (0, colour.HS_MIN_SAT, colour.HS_MIN_VAL), (180, 255, 255))
        want = cv2.bitwise_and(bp, valid)
        assert np.array_equal(np.where(hsv[..., 2] >= colour.HS_MIN_VAL, model.table(), 0), want)


@pytest.mark.parametrize("name", ["msepf", "guided"])
def test_a_tracker_runs_without_numba_until_init_which_says_what_to_install(name, monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba raises ImportError
    t = tracker.make(name)  # importing and making trackers needs no numba
    frame = np.zeros((64, 64, 3), np.uint8)
    with pytest.raises(kernels.KernelsUnavailable) as err:
        t.init(frame, (10, 10, 20, 20))
    message = str(err.value)
    assert "\n" not in message and kernels.INSTALL in message
