"""Procedural textures, made once per episode from the episode's ``rng``.

Multiplicative textures are uint8 with 128 meaning 1.0 (so ``cv2.multiply(img, tex, scale=1/128)``
applies them): skin (blotches, redness), fabric (weave and folds), wood and cardboard.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Skin detail: low-frequency blotches (sigma [px], relative amplitude), and no pores: at a
#: webcam's resolution, after its denoising and compression, skin has no fine grain of its own
#: (``handtrack fidelity``'s ``hand_grain``), and pores would seed LK features all over the
#: palm, where real hands have them at their outline (docs/tuning.md).
SKIN_BLOTCH = (6.0, 0.025)
SKIN_REDNESS = 0.012


def smooth_noise(shape: tuple[int, ...], sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Gaussian-smoothed noise with unit standard deviation."""
    n = cv2.GaussianBlur(rng.normal(0, 1, shape).astype(np.float32), (0, 0), sigma)
    return n / max(float(n.std()), 1e-6)


def to_multiplier(m: np.ndarray) -> np.ndarray:
    """Float multiplier map (1.0 neutral) to the uint8 form with 128 = 1.0."""
    return np.clip(np.round(m * 128), 0, 255).astype(np.uint8)


def skin_detail(size: int, rng: np.random.Generator, colour: bool = True) -> np.ndarray:
    """(size, size, 3) skin texture multiplier: blotches and a redness variation.

    With ``colour=False``, (size, size) luminance only: cheaper to apply every frame.
    """
    luma = 1 + SKIN_BLOTCH[1] * smooth_noise((size, size), SKIN_BLOTCH[0], rng)
    if not colour:
        return to_multiplier(luma)
    red = SKIN_REDNESS * smooth_noise((size, size), 10.0, rng)
    m = np.stack([luma * (1 + red), luma * (1 - red / 2), luma * (1 - red / 2)], -1)
    return to_multiplier(m)


def fabric(height: int, width: int, rng: np.random.Generator, folds: float = 0.12,
           weave: float = 0.05) -> np.ndarray:
    """(h, w) fabric multiplier: fine weave (``weave``: its relative std) plus soft folds."""
    weave = weave * smooth_noise((height, width), 0.6, rng)
    fold = folds * smooth_noise((height, width), 18.0, rng)
    return to_multiplier(1 + weave + fold)


def wood(height: int, width: int, rng: np.random.Generator) -> np.ndarray:
    """(h, w) wood-grain multiplier: stretched noise along x, with rings."""
    grain = cv2.GaussianBlur(rng.normal(0, 1, (height, width)).astype(np.float32), (0, 0),
                             sigmaX=25, sigmaY=1.2)
    grain /= max(float(grain.std()), 1e-6)
    rings = np.sin(np.linspace(0, 18, height))[:, None] * 0.5
    return to_multiplier(1 + 0.07 * grain + 0.04 * rings)


def apply(img: np.ndarray, tex: np.ndarray, mask: np.ndarray | None = None) -> None:
    """Multiply ``img`` by texture ``tex`` (128 = 1.0) in place, optionally under ``mask``."""
    if tex.ndim == 2 and img.ndim == 3:
        tex = cv2.merge([tex, tex, tex])
    out = cv2.multiply(np.ascontiguousarray(img), np.ascontiguousarray(tex), scale=1 / 128)
    if mask is None:
        img[...] = out
    else:
        np.copyto(img, out, where=mask[..., None].astype(bool))
