"""A room's mixed light: a fill of another colour colours the shade of rounded skin, and leaves
what a flat surface shows (the room's light, which the white balance reads) as it was."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from handsim.render.skin import shading_rgb
from handsim.world.lighting import LUMA, key_over_room, light_rgb
from handsim.world.settings import Lighting

SKIN = np.array([200.0, 150.0, 120.0])  # a light skin tone, sRGB


def _saturation(rgb: np.ndarray) -> np.ndarray:
    hsv = cv2.cvtColor(np.clip(rgb, 0, 255).astype(np.uint8)[None], cv2.COLOR_RGB2HSV)[0]
    return hsv[:, 1].astype(float)


def _lit(lighting: Lighting, shading: np.ndarray) -> np.ndarray:
    """SKIN under grey shading values (1 = nominal), through the mixed light."""
    m8 = np.round(shading * 128).astype(np.uint8)[None]
    return SKIN * shading_rgb(m8, key_over_room(lighting))[0] / 128


def test_without_a_fill_shading_is_grey():
    assert np.allclose(key_over_room(Lighting(fill=0.0)), 1.0)
    m8 = np.array([[60, 128, 200]], np.uint8)
    assert np.array_equal(shading_rgb(m8, np.ones(3)), cv2.cvtColor(m8, cv2.COLOR_GRAY2RGB))


def test_a_warm_fill_makes_skin_more_saturated_in_its_shade():
    shading = np.array([0.6, 1.0, 1.3])
    warm = _saturation(_lit(Lighting(fill=0.4, fill_temperature_k=2700), shading))
    grey = _saturation(_lit(Lighting(fill=0.0), shading))
    assert grey[0] == pytest.approx(grey[2], abs=2)  # grey shading keeps the skin's saturation
    assert warm[0] > warm[1] + 10 > warm[2] + 20  # saturation falls as the light rises
    # Real webcam hands: saturation as brightness^-0.36 to ^-0.85.
    slope = np.polyfit(np.log(shading), np.log(warm), 1)[0]
    assert -1.2 < slope < -0.3


def test_the_room_s_light_is_unchanged_where_a_surface_is_lit_as_a_flat_one():
    for lighting in (Lighting(fill=0.4, fill_temperature_k=2700),
                     Lighting(fill=0.6, fill_temperature_k=9000, fill_tint=0.5)):
        assert np.allclose(_lit(lighting, np.array([1.0])), SKIN, atol=1.0)


def test_a_cool_fill_colours_the_shade_the_other_way_and_a_tint_purples_it():
    cool = _saturation(_lit(Lighting(fill=0.4, fill_temperature_k=9000), np.array([0.6, 1.3])))
    assert cool[0] < cool[1]
    # A magenta fill: the shade loses less red and blue than green.
    shade = _lit(Lighting(fill=0.5, fill_temperature_k=6500, fill_tint=0.6), np.array([0.6]))[0]
    grey = _lit(Lighting(fill=0.0), np.array([0.6]))[0]
    assert shade[1] / grey[1] < shade[0] / grey[0] and shade[1] / grey[1] < shade[2] / grey[2]


def test_lights_are_at_unit_luminance_and_a_fill_cannot_take_more_than_the_room_has():
    for k, tint in ((2700, 0.0), (6500, 0.5), (9000, -0.4)):
        assert float(LUMA @ light_rgb(k, tint)) == pytest.approx(1.0)
    key = key_over_room(Lighting(temperature_k=9000, fill=0.8, fill_temperature_k=2000))
    assert np.all(key > 0)
