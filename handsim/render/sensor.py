"""The webcam's sensor and pipeline: noise and compression (motion blur: :mod:`~.blur`).

Fresh Gaussian noise for a 640x480x3 frame costs 10-16 ms here, so the noise is drawn once per
episode into a tile a little larger than the frame, slightly blurred and mixed across channels as
a Bayer sensor's demosaicing leaves it, its colour part cut as a webcam's chroma denoising cuts
it, and added each frame at a random offset, scaled by the pixel's brightness as shot noise is,
with saturating ``cv2`` operations.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Extra tile size beyond the frame [px]: the range of the random offset.
TILE_MARGIN = 64
#: Demosaicing spreads noise over ~1 px and correlates channels.
NOISE_BLUR_SIGMA, NOISE_CHANNEL_MIX = 0.6, 0.35
#: Grey (BT.601 luma, as ``cv2``'s RGB2GRAY) weights of R, G, B.
GREY_WEIGHTS = (0.299, 0.587, 0.114)
#: The share of the noise's colour (each channel's departure from the grey's noise) a webcam's
#: chroma denoising leaves: real webcam clips' temporal noise in still, flat 8x8 blocks reads
#: 0.16-0.53 times as much in Cr and Cb as in Y (median 0.36, three clips),
#: demosaiced noise alone 0.76; this leaves 0.36 (at the default sigma the frame's rounding to
#: whole DN adds colour noise of its own, 0.65).
CHROMA_KEEP = 0.44
#: Noise by brightness, matched to the temporal noise ``handtrack fidelity`` reads in real
#: webcam clips' still, flat 8x8 blocks (docs/tuning.md): its std grows as
#: sqrt(READ + SHOT * level) [DN] and highlights above KNEE lose it as they near clipping and
#: the pipeline flattens them. ``sigma`` is the curve's value at mid grey in one channel.
READ_VAR, SHOT_VAR, KNEE = 0.13, 0.009, 100.0
MID_GREY = 128.0
#: Fixed point: the tile holds |noise| x TILE_ONE for unit sigma, the sigma map SIGMA_ONE x DN.
TILE_ONE, SIGMA_ONE = 32.0, 8.0


def sigma_curve(level: np.ndarray, sigma: float) -> np.ndarray:
    """Noise std [DN] at pixel ``level`` (0-255) for a camera whose mid-grey noise is ``sigma``."""
    def shape(x):
        return np.sqrt(READ_VAR + SHOT_VAR * x) * np.clip((255.0 - x) / (255.0 - KNEE), 0.0, 1.0)

    return sigma * shape(np.asarray(level, np.float64)) / shape(MID_GREY)


class NoiseTile:
    """Precomputed unit noise, split into positive and negative uint8 parts, scaled per pixel
    by the frame's brightness (:func:`sigma_curve`) when applied."""

    def __init__(self, sigma: float, height: int, width: int, rng: np.random.Generator) -> None:
        self.height, self.width = height, width
        shape = (height + TILE_MARGIN, width + TILE_MARGIN, 3)
        noise = rng.normal(0, 1, shape).astype(np.float32)
        noise = cv2.GaussianBlur(noise, (0, 0), NOISE_BLUR_SIGMA)
        noise += NOISE_CHANNEL_MIX * noise.mean(axis=2, keepdims=True)
        grey = (noise @ np.asarray(GREY_WEIGHTS, np.float32))[..., None]
        noise = grey + CHROMA_KEEP * (noise - grey)
        noise *= TILE_ONE / max(float(noise.std()), 1e-9)  # each channel's std: sigma
        self.pos = np.clip(np.round(noise), 0, 255).astype(np.uint8)
        self.neg = np.clip(np.round(-noise), 0, 255).astype(np.uint8)
        self.sigma, self.scale = sigma, 1.0
        self.lut = _sigma_lut(sigma)

    def apply(self, frame: np.ndarray, rng: np.random.Generator, cover=None,
              scale: float = 1.0) -> None:
        """Add the noise to ``frame`` in place, at a random offset, ``scale`` times ``sigma``;
        with ``cover`` ((x, y), alpha), only where that layer covers the frame, in proportion
        to its coverage (a plate keeps its own camera's noise)."""
        if self.sigma <= 0:
            return
        if scale != self.scale:  # the camera's gain changed: a new table, 256 entries
            self.scale, self.lut = scale, _sigma_lut(self.sigma * scale)
        oy, ox = rng.integers(0, TILE_MARGIN, 2)
        box = _cover_box(cover, frame.shape) if cover is not None else (0, 0, self.width,
                                                                          self.height)
        if box is None:
            return
        x0, y0, x1, y1 = box
        target = frame[y0:y1, x0:x1]
        sl = np.s_[oy + y0:oy + y1, ox + x0:ox + x1]
        level = cv2.LUT(cv2.cvtColor(target, cv2.COLOR_RGB2GRAY), self.lut)
        if cover is not None:
            (x, y), alpha = cover
            cv2.multiply(level, alpha[y0 - y:y1 - y, x0 - x:x1 - x], dst=level, scale=1 / 255)
        level = cv2.cvtColor(level, cv2.COLOR_GRAY2RGB)
        scale = 1.0 / (TILE_ONE * SIGMA_ONE)
        cv2.add(target, cv2.multiply(self.pos[sl], level, scale=scale), dst=target)
        cv2.subtract(target, cv2.multiply(self.neg[sl], level, scale=scale), dst=target)


def _sigma_lut(sigma: float) -> np.ndarray:
    """(256,) uint8: the noise std at each level, in SIGMA_ONE fixed point."""
    return np.clip(np.round(sigma_curve(np.arange(256), sigma) * SIGMA_ONE), 0, 255).astype(
        np.uint8)


def _cover_box(cover, shape) -> tuple[int, int, int, int] | None:
    """The frame box (x0, y0, x1, y1) a layer at ((x, y), alpha) covers, or None."""
    (x, y), alpha = cover
    x0, y0 = max(x, 0), max(y, 0)
    x1, y1 = min(x + alpha.shape[1], shape[1]), min(y + alpha.shape[0], shape[0])
    return (x0, y0, x1, y1) if x1 > x0 and y1 > y0 else None


def _cover_mask(cover, box) -> np.ndarray:
    (x, y), alpha = cover
    x0, y0, x1, y1 = box
    return alpha[y0 - y:y1 - y, x0 - x:x1 - x] > 0


def jpeg_cover(frame: np.ndarray, quality: int, cover) -> None:
    """Compress only what a layer at ``cover`` ((x, y), alpha) covers, in place: the box
    around it, aligned to JPEG's 8x8 blocks, is round-tripped and its covered pixels kept."""
    box = _cover_box(cover, frame.shape)
    if box is None:
        return
    x0, y0, x1, y1 = box
    bx0, by0 = x0 // 8 * 8, y0 // 8 * 8
    bx1, by1 = min(-(-x1 // 8) * 8, frame.shape[1]), min(-(-y1 // 8) * 8, frame.shape[0])
    crop = frame[by0:by1, bx0:bx1]
    mask = np.zeros(crop.shape[:2], bool)
    mask[y0 - by0:y1 - by0, x0 - bx0:x1 - bx0] = _cover_mask(cover, box)
    np.copyto(crop, jpeg(np.ascontiguousarray(crop), quality), where=mask[..., None])


def jpeg(frame: np.ndarray, quality: int) -> np.ndarray:
    """Round-trip ``frame`` through JPEG at ``quality`` (1-100), as an MJPEG webcam does."""
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(frame, cv2.COLOR_RGB2BGR),
                           [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    return cv2.cvtColor(cv2.imdecode(buf, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
