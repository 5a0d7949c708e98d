"""Skin as drawn: per-person tones and body-region tints, on the skin locus.

A person's tone is drawn around their base colour inside the skin locus
(:mod:`handsim.world.chromaticity`); regions differ as real skin does (palms lighter and pinker than
the back of the hand, the forearm slightly darker, the face redder at the cheeks). Shading
lights them in colour: a room's key light on the side facing it, its fill in the shade
(:func:`shading_rgb`), so skin is more saturated in its shade than where the key falls on it, as
real hands and faces are under a room's mixed light.
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.world.chromaticity import REGION_TINT, SKIN_LOCUS_G, SKIN_LOCUS_R, chromaticity

#: Per-episode tone variation: relative luminance and chromaticity shift (1 sigma).
TONE_LUMA_SIGMA, TONE_CHROMA_SIGMA = 0.04, 0.006


def draw_tone(base_rgb: tuple[int, int, int], rng: np.random.Generator) -> np.ndarray:
    """The episode's skin tone: the person's base varied in luminance and along the locus."""
    base = np.asarray(base_rgb, dtype=np.float64)
    total = base.sum()
    r, g = chromaticity(base) + rng.normal(0, TONE_CHROMA_SIGMA, 2)
    r = np.clip(r, *SKIN_LOCUS_R)
    g = np.clip(g, *SKIN_LOCUS_G)
    total *= 1 + rng.normal(0, TONE_LUMA_SIGMA)
    return np.clip(np.array([r, g, 1 - r - g]) * total, 0, 255)


def region(tone: np.ndarray, name: str) -> np.ndarray:
    """The tone tinted for a body region (see ``REGION_TINT``), as float RGB."""
    return np.clip(tone * np.asarray(REGION_TINT[name]), 0, 255)


def shading_rgb(light8: np.ndarray, key: np.ndarray) -> np.ndarray:
    """(h, w, 3) uint8 per-channel multiplier (128 = 1) of an (h, w) uint8 grey shading map
    (128 = 1) under a mixed light: channel c is 1 + (m - 1) ``key[c]`` for shading m, ``key``
    the key light over the room's (:func:`handsim.world.lighting.key_over_room`; all ones: the
    grey map in every channel)."""
    k = np.asarray(key, np.float64)
    if np.all(k == 1):
        return cv2.cvtColor(light8, cv2.COLOR_GRAY2RGB)
    level = np.arange(256.0)
    # One table a channel, on the grey map: half the time of a three-channel table.
    return cv2.merge([cv2.LUT(light8, np.clip(np.round(128.0 + (level - 128.0) * kc), 0, 255)
                              .astype(np.uint8)) for kc in k])
