"""The webcam's sensor and pipeline: noise and compression (motion blur: :mod:`~.blur`).

Fresh Gaussian noise for a 640x480x3 frame costs 10-16 ms here, so the noise is drawn once per
episode into a tile a little larger than the frame, slightly blurred and mixed across channels as
a Bayer sensor's demosaicing leaves it, and added each frame at a random offset with two
saturating ``cv2`` operations.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Extra tile size beyond the frame [px]: the range of the random offset.
TILE_MARGIN = 64
#: Demosaicing spreads noise over ~1 px and correlates channels.
NOISE_BLUR_SIGMA, NOISE_CHANNEL_MIX = 0.6, 0.35


class NoiseTile:
    """Precomputed signed noise, split into positive and negative uint8 parts."""

    def __init__(self, sigma: float, height: int, width: int, rng: np.random.Generator) -> None:
        self.height, self.width = height, width
        shape = (height + TILE_MARGIN, width + TILE_MARGIN, 3)
        noise = rng.normal(0, 1, shape).astype(np.float32)
        noise = cv2.GaussianBlur(noise, (0, 0), NOISE_BLUR_SIGMA)
        noise += NOISE_CHANNEL_MIX * noise.mean(axis=2, keepdims=True)
        noise *= sigma / max(float(noise.std()), 1e-9)
        self.pos = np.clip(np.round(noise), 0, 255).astype(np.uint8)
        self.neg = np.clip(np.round(-noise), 0, 255).astype(np.uint8)
        self.sigma = sigma

    def apply(self, frame: np.ndarray, rng: np.random.Generator) -> None:
        """Add the noise to ``frame`` in place, at a random offset."""
        if self.sigma <= 0:
            return
        oy, ox = rng.integers(0, TILE_MARGIN, 2)
        sl = np.s_[oy:oy + self.height, ox:ox + self.width]
        cv2.add(frame, self.pos[sl], dst=frame)
        cv2.subtract(frame, self.neg[sl], dst=frame)


def jpeg(frame: np.ndarray, quality: int) -> np.ndarray:
    """Round-trip ``frame`` through JPEG at ``quality`` (1-100), as an MJPEG webcam does."""
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(frame, cv2.COLOR_RGB2BGR),
                           [cv2.IMWRITE_JPEG_QUALITY, int(quality)])
    return cv2.cvtColor(cv2.imdecode(buf, cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
