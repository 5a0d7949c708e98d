"""Shading of drawn shapes as lit height fields.

A silhouette's alpha, blurred at about half a limb's width, is a smooth height field: high in
the middle of a finger or a cheek, falling to its edge. Lambert's law on that surface, with the
key light's image-plane direction and an ambient term, gives the rounded look of a finger or a
face from one Gaussian blur and two Sobel filters, without any per-shape drawing.
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.render.skin import shading_rgb

#: Edge darkening: an edge pixel keeps this fraction of its brightness (limb darkening).
EDGE_FLOOR = 0.72


def shade_map(alpha: np.ndarray, light_dir: np.ndarray, sigma: float, strength: float
              ) -> np.ndarray:
    """(h, w) float32 multiplier ~1 for a uint8 ``alpha`` lit from ``light_dir`` (image x, y)."""
    h = cv2.GaussianBlur(alpha.astype(np.float32) * (1 / 255.0), (0, 0), sigma)
    gx = cv2.Sobel(h, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(h, cv2.CV_32F, 0, 1, ksize=3)
    # A dome's surface faces outward, down its height gradient; it is lit where that faces
    # the light.
    k = -strength * sigma * 1.2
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
    small = alpha if scale == 1 else downscale(alpha, scale)
    m8 = cv2.convertScaleAbs(shade_map(small, light_dir, sigma / scale, strength), alpha=128.0)
    return m8 if scale == 1 else upscale(m8, scale, (h, w))


def downscale(image: np.ndarray, scale: int) -> np.ndarray:
    """``image`` at 1/``scale`` by area, padded to whole cells by its edge: an exact factor is
    OpenCV's fast path (4x faster than a fractional one), and every cell covers the same
    ``scale`` x ``scale`` pixels."""
    h, w = image.shape[:2]
    ph, pw = -h % scale, -w % scale
    if ph or pw:
        image = cv2.copyMakeBorder(image, 0, ph, 0, pw, cv2.BORDER_REPLICATE)
    return cv2.resize(image, ((w + pw) // scale, (h + ph) // scale),
                      interpolation=cv2.INTER_AREA)


def upscale(small: np.ndarray, scale: int, shape: tuple[int, int]) -> np.ndarray:
    """A :func:`downscale` map back at full resolution, cropped to ``shape`` (h, w)."""
    sh, sw = small.shape[:2]
    big = cv2.resize(small, (sw * scale, sh * scale), interpolation=cv2.INTER_LINEAR)
    return big[:shape[0], :shape[1]]


def shade_inside(alpha: np.ndarray, light_dir: np.ndarray, sigma: float, strength: float,
                 scale: int = 1) -> np.ndarray:
    """:func:`shade8` inside ``alpha`` and neutral (128) outside it: the rounding of parts that
    lie over another surface (a fist's folded fingers over its palm)."""
    m8 = shade8(alpha, light_dir, sigma, strength, scale)
    return cv2.add(cv2.multiply(m8, alpha, scale=1 / 255),
                   cv2.multiply(cv2.bitwise_not(alpha), 128, scale=1 / 255, dtype=cv2.CV_8U))


def apply_shading(rgb: np.ndarray, alpha: np.ndarray, light_dir: np.ndarray, sigma: float,
                  strength: float, scale: int = 1, key: np.ndarray | None = None) -> np.ndarray:
    """``rgb`` times the shading of ``alpha``, as a new array; ``key``: the key light over the
    room's (:func:`handsim.world.lighting.key_over_room`), which colours the shading (None:
    grey)."""
    m8 = shade8(alpha, light_dir, sigma, strength, scale)
    return cv2.multiply(np.ascontiguousarray(rgb), shading_rgb(m8, np.ones(3) if key is None
                                                              else key), scale=1 / 128)


#: Cast shadow of the hand and arm on what lies just behind them (face, body): its darkness,
#: softness and offset away from the light, the last two as shares of the hand's length [px].
SHADOW_DARKNESS, SHADOW_SOFTNESS, SHADOW_OFFSET = 0.25, 0.06, 0.05


def cast_shadow(frame: np.ndarray, alpha: np.ndarray, at: tuple[int, int],
                light_dir: np.ndarray, hand_px: float, scale: int = 4) -> None:
    """Darken ``frame`` in place under a soft copy of ``alpha`` (placed at ``at`` = (x, y))
    moved away from the light: the occlusion edge a hand has over a face, lit by a room's
    diffuse light. Computed at 1/``scale`` resolution (it is smooth)."""
    h, w = alpha.shape
    x0, y0 = at
    fh, fw = frame.shape[:2]
    h, w = min(h, fh - y0), min(w, fw - x0)
    if h <= scale or w <= scale:
        return
    small = downscale(alpha[:h, :w], scale)
    shift = -np.asarray(light_dir, float) * SHADOW_OFFSET * hand_px / scale
    move = np.float32([[1, 0, shift[0]], [0, 1, shift[1]]])
    small = cv2.warpAffine(small, move, (small.shape[1], small.shape[0]))
    small = cv2.GaussianBlur(small, (0, 0), max(SHADOW_SOFTNESS * hand_px / scale, 0.5))
    keep = upscale(cv2.convertScaleAbs(small, alpha=-SHADOW_DARKNESS, beta=255), scale, (h, w))
    region = frame[y0:y0 + h, x0:x0 + w]
    region[:] = cv2.multiply(region, cv2.cvtColor(keep, cv2.COLOR_GRAY2RGB), scale=1 / 255)
