"""Skin as drawn: per-person tones and body-region tints, on the skin locus.

A person's tone is drawn around their base colour inside the skin locus
(:mod:`handsim.world.colour`); regions differ as real skin does (palms lighter and pinker than
the back of the hand, the forearm slightly darker, the face redder at the cheeks).
"""

from __future__ import annotations

import numpy as np

from handsim.world.colour import SKIN_LOCUS_G, SKIN_LOCUS_R, chromaticity

#: Per-episode tone variation: relative luminance and chromaticity shift (1 sigma).
TONE_LUMA_SIGMA, TONE_CHROMA_SIGMA = 0.04, 0.006
#: Region multipliers on the base tone (R, G, B), from photographs of hands and faces, with the
#: red balance matched to real webcam clips (``handtrack fidelity``: real hands' chromaticity r
#: 0.404-0.436, faces' 0.331-0.413, so a face reads less red than the hand beside it).
REGION_TINT = {
    "palm": (1.04, 1.02, 1.03),  # lighter than the back
    "back": (0.98, 1.0, 1.01),
    "forearm": (0.96, 0.96, 0.95),
    "face": (0.91, 0.99, 1.06),
    "cheek": (0.98, 0.94, 0.96),
    "tip": (1.03, 0.97, 0.97),  # fingertip pads, redder than the palm
    "nail": (1.08, 1.04, 1.06),
    "shadow": (0.62, 0.56, 0.55),
}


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
