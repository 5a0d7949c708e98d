"""Chromaticity in the world: the skin locus every complexion lies on, the tints of body
regions, and the light's colour.

Skin chromaticities (r = R/(R+G+B), g = G/(R+G+B)) of every complexion fall in a narrow band,
the skin locus (Soriano et al., "Skin detection in video under changing illumination
conditions", 2000): r ~ 0.36-0.56, g ~ 0.27-0.37. The webcam frames in the shared reference
measure r = 0.41-0.44, g = 0.31 on the hand. A scenario's person is validated against it; the
light's colour temperature reaches the frame through a webcam's partial auto white balance.
"""

from __future__ import annotations

import numpy as np

SKIN_LOCUS_R = (0.36, 0.56)
SKIN_LOCUS_G = (0.27, 0.37)
#: The camera's white balance is set for this temperature [K] and corrects only part of any
#: departure from it, as webcam auto white balance does.
WHITE_POINT_K, AWB_STRENGTH = 5500.0, 0.6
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


def chromaticity(rgb: np.ndarray) -> np.ndarray:
    """(…, 2) normalised r, g of (…, 3) RGB values."""
    rgb = np.asarray(rgb, dtype=np.float64)
    return rgb[..., :2] / np.maximum(rgb.sum(-1, keepdims=True), 1e-9)


def skin_locus_mask(rgb: np.ndarray) -> np.ndarray:
    """(...) bool: which of the (..., 3) RGB values have a chromaticity on the skin locus."""
    r, g = np.moveaxis(chromaticity(rgb), -1, 0)
    return (r >= SKIN_LOCUS_R[0]) & (r <= SKIN_LOCUS_R[1]) & (g >= SKIN_LOCUS_G[0]) & (
        g <= SKIN_LOCUS_G[1])


def in_skin_locus(rgb: np.ndarray) -> bool:
    return bool(skin_locus_mask(rgb))


def blackbody_rgb(kelvin: float) -> np.ndarray:
    """Approximate linear-ish sRGB of a blackbody at ``kelvin`` (Tanner Helland's fit), max 1."""
    t = kelvin / 100.0
    if t <= 66:
        r = 255.0
        g = 99.4708025861 * np.log(t) - 161.1195681661
        b = 0.0 if t <= 19 else 138.5177312231 * np.log(t - 10) - 305.0447927307
    else:
        r = 329.698727446 * (t - 60) ** -0.1332047592
        g = 288.1221695283 * (t - 60) ** -0.0755148492
        b = 255.0
    rgb = np.clip(np.array([r, g, b], dtype=np.float64), 1, 255)
    return rgb / rgb.max()
