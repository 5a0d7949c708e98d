"""The webcam's noise follows brightness as the real webcam's measured noise does."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.render.sensor import NoiseTile, sigma_curve


def _noise_at(level: int, sigma: float = 1.45) -> float:
    tile = NoiseTile(sigma, 120, 160, np.random.default_rng(0))
    frame = np.full((120, 160, 3), level, np.uint8)
    tile.apply(frame, np.random.default_rng(1))
    return float(frame.astype(np.float64).std())


def test_noise_grows_from_the_dark_to_mid_grey_and_fades_toward_clipping():
    dark, mid, bright = _noise_at(40), _noise_at(128), _noise_at(235)
    assert dark < mid and bright < 0.5 * mid
    assert mid == pytest.approx(1.45, rel=0.15)  # sigma is the mid-grey value of one channel


def test_the_curve_is_the_documented_one_and_zero_noise_is_none():
    assert sigma_curve(np.array([128.0]), 2.0)[0] == pytest.approx(2.0)
    assert sigma_curve(np.array([255.0]), 2.0)[0] == 0.0
    assert _noise_at(128, sigma=0.0) == 0.0


def test_more_gain_more_noise():
    from handsim.render.sensor import NoiseTile

    tile = NoiseTile(1.0, 120, 160, np.random.default_rng(0))
    stds = []
    for scale in (1.0, 2.0):
        frame = np.full((120, 160, 3), 128, np.uint8)
        tile.apply(frame, np.random.default_rng(1), scale=scale)
        stds.append(frame.astype(float).std())
    assert stds[1] == pytest.approx(2 * stds[0], rel=0.15)


def test_the_noise_is_mostly_grey_as_a_webcam_s_chroma_denoising_leaves_it():
    # Real webcams: temporal noise in Cr and Cb 0.16-0.53 of that in Y (median 0.36).
    import cv2

    before = np.full((240, 320, 3), 128, np.uint8)
    tile = NoiseTile(4.0, 240, 320, np.random.default_rng(0))
    a, b = before.copy(), before.copy()
    tile.apply(a, np.random.default_rng(1))
    tile.apply(b, np.random.default_rng(2))
    d = cv2.cvtColor(a, cv2.COLOR_RGB2YCrCb).astype(float) - cv2.cvtColor(
        b, cv2.COLOR_RGB2YCrCb).astype(float)
    luma, chroma = d[..., 0].std(), (d[..., 1].std() + d[..., 2].std()) / 2
    assert 0.25 < chroma / luma < 0.5
    assert a.astype(float).std() == pytest.approx(4.0, rel=0.15)  # each channel's std: sigma
