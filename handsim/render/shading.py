"""Shading of drawn shapes as lit height fields.

A silhouette's alpha, blurred at about half a limb's width, is a smooth height field: high in
the middle of a finger or a cheek, falling to its edge. Lambert's law on that surface, with the
key light's image-plane direction and an ambient term, gives the rounded look of a finger or a
face from one Gaussian blur and two Sobel filters, without any per-shape drawing.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Edge darkening: an edge pixel keeps this fraction of its brightness (limb darkening).
EDGE_FLOOR = 0.72


def shade_map(alpha: np.ndarray, light_dir: np.ndarray, sigma: float, strength: float
              ) -> np.ndarray:
    """(h, w) float32 multiplier ~1 for a uint8 ``alpha`` lit from ``light_dir`` (image x, y)."""
    h = cv2.GaussianBlur(alpha.astype(np.float32) * (1 / 255.0), (0, 0), sigma)
    gx = cv2.Sobel(h, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(h, cv2.CV_32F, 0, 1, ksize=3)
    # The surface faces up the height gradient; it is lit where that faces the light.
    k = strength * sigma * 1.2
    facing = cv2.addWeighted(gx, k * float(light_dir[0]), gy, k * float(light_dir[1]), 1.0)
    np.clip(facing, 1 - strength, 1 + strength, out=facing)
    edge = cv2.min(h * (2 * (1 - EDGE_FLOOR)) + EDGE_FLOOR, 1.0)
    return cv2.multiply(facing, edge)


def shade8(alpha: np.ndarray, light_dir: np.ndarray, sigma: float, strength: float,
           scale: int = 1) -> np.ndarray:
    """:func:`shade_map` as uint8 (128 = 1.0) at full size, computed at 1/``scale`` resolution.

    The map is smooth, so computing it at a quarter of the resolution loses nothing visible.
    """
    h, w = alpha.shape
    small = alpha if scale == 1 else cv2.resize(alpha, (max(1, w // scale), max(1, h // scale)),
                                                interpolation=cv2.INTER_AREA)
    m8 = cv2.convertScaleAbs(shade_map(small, light_dir, sigma / scale, strength), alpha=128.0)
    return m8 if scale == 1 else cv2.resize(m8, (w, h), interpolation=cv2.INTER_LINEAR)


def apply_shading(rgb: np.ndarray, alpha: np.ndarray, light_dir: np.ndarray, sigma: float,
                  strength: float, scale: int = 1) -> np.ndarray:
    """``rgb`` times the shading of ``alpha``, as a new array."""
    m8 = shade8(alpha, light_dir, sigma, strength, scale)
    return cv2.multiply(np.ascontiguousarray(rgb), cv2.cvtColor(m8, cv2.COLOR_GRAY2RGB),
                        scale=1 / 128)
