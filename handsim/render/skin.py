"""Skin as drawn: per-person tones and body-region tints, on the skin locus.

A person's tone is drawn around their base colour inside the skin locus
(:mod:`handsim.world.chromaticity`); regions differ as real skin does (palms lighter and pinker than
the back of the hand, the forearm slightly darker, the face redder at the cheeks).
"""

from __future__ import annotations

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
