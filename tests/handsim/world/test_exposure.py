"""The webcam's automatic exposure and white balance: brightness kept, at the price of blur and
noise in dim light, with a lag."""

import dataclasses
import math

import numpy as np
import pytest

from handsim.world.chromaticity import AWB_STRENGTH, WHITE_POINT_K, blackbody_rgb
from handsim.world.exposure import MAX_EXPOSURE, auto_exposure, lag, white_balance
from handsim.world.settings import CameraConfig

CAM = CameraConfig()  # exposure 0.5 of the frame time, gain up to 8, 0.5 s


def test_the_lag_has_its_time_constant():
    step = np.r_[np.zeros(1), np.ones(300)]
    out = lag(step, 30, 0.5)
    assert out[0] == 0 and out[15] == pytest.approx(1 - math.exp(-1), abs=0.02)
    assert out[-1] == pytest.approx(1, abs=1e-6)


def test_in_dim_light_the_exposure_lengthens_first_then_the_gain_rises():
    light = np.r_[np.ones(5), np.full(295, 0.25)]
    exposure, gain, brightness = auto_exposure(light, 30, CAM)
    assert exposure[0] == 0.5 and gain[0] == 1 and brightness[0] == 1
    assert brightness[6] < 0.35  # the lag: the picture darkens first
    assert exposure[-1] == pytest.approx(MAX_EXPOSURE) and gain[-1] == pytest.approx(2, rel=1e-3)
    assert brightness[-1] == pytest.approx(1, rel=1e-3)
    assert np.all(exposure[gain > 1] == MAX_EXPOSURE)  # gain only once the shutter is open
    assert np.all(np.diff(exposure) >= 0)


def test_beyond_its_reach_the_picture_darkens():
    exposure, gain, brightness = auto_exposure(np.full(200, 0.02), 30, CAM)
    assert gain[-1] == pytest.approx(8) and brightness[-1] == pytest.approx(0.02 * 2 * 8)


def test_in_bright_light_the_exposure_shortens():
    exposure, gain, brightness = auto_exposure(np.r_[np.ones(5), np.full(200, 2.0)], 30, CAM)
    assert exposure[-1] == pytest.approx(0.25, rel=1e-3) and gain[-1] == 1
    assert brightness[6] > 1.5 and brightness[-1] == pytest.approx(1, rel=1e-3)


def test_without_auto_exposure_the_picture_follows_the_room():
    off = dataclasses.replace(CAM, auto_exposure=False)
    light = np.linspace(1, 0.3, 50)
    exposure, gain, brightness = auto_exposure(light, 30, off)
    assert np.all(exposure == 0.5) and np.all(gain == 1) and np.allclose(brightness, light)


def test_white_balance_settles_to_its_partial_correction_with_a_lag():
    k = np.r_[np.full(10, 5000.0), np.full(300, 3000.0)]
    out = white_balance(k, 30, CAM)
    ratio = blackbody_rgb(3000) / blackbody_rgb(WHITE_POINT_K)
    settled = ratio ** (1 - AWB_STRENGTH)
    assert np.allclose(out[-1], settled / settled.mean(), atol=1e-3)
    # Just after the change the camera still corrects for the old light: a stronger cast.
    cast = lambda g: g[0] / g[2]  # noqa: E731
    assert cast(out[11]) > cast(out[-1]) > cast(out[0])


def test_a_default_room_holds_as_still_as_a_real_webcam_and_a_flickering_one_beats():
    from handsim.world.lighting import LightingTimeline
    from handsim.world.settings import Lighting

    def change(lighting):  # the picture's relative change frame to frame, median
        room = LightingTimeline(lighting, 300, 30, np.random.default_rng(0)).gain
        brightness = auto_exposure(room, 30, CAM)[2]
        return float(np.median(np.abs(np.diff(brightness) / brightness[:-1])))

    # Real webcam clips change 0.05-0.10 % a frame (median; handtrack fidelity light_change).
    assert change(Lighting()) < 0.001
    assert change(Lighting(flicker=0.01)) > 0.005  # a 1 % mains beat, asked for
