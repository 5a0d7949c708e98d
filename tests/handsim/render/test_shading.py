"""Shading: a drawn shape is brighter on the side the key light comes from."""

import cv2
import numpy as np
import pytest

from handsim.render.shading import cast_shadow, shade_map


@pytest.mark.parametrize("light", [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (-0.6, -0.8)])
def test_a_disc_is_brighter_toward_the_light(light):
    alpha = np.zeros((121, 121), np.uint8)
    cv2.circle(alpha, (60, 60), 45, 255, -1)
    m = shade_map(alpha, np.array(light), 12, 0.35)
    lx, ly = light
    near = m[int(60 + 30 * ly), int(60 + 30 * lx)]
    far = m[int(60 - 30 * ly), int(60 - 30 * lx)]
    assert near > 1.1 > 0.9 > far


def test_the_shadow_falls_away_from_the_light():
    frame = np.full((120, 160, 3), 200, np.uint8)
    alpha = np.zeros((60, 60), np.uint8)
    cv2.circle(alpha, (30, 30), 20, 255, -1)
    cast_shadow(frame, alpha, (50, 30), np.array([-1.0, 0.0]), 100.0)
    left, right = frame[60, 40:70].mean(), frame[60, 80:110].mean()
    assert right < left
