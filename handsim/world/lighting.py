"""Illumination over a clip: exposure gain, colour temperature and flicker, frame by frame.

The frame is composed under neutral light and then mapped through one per-channel lookup table
per frame (``cv2.LUT``, ~0.1 ms), which applies the gain, the light's colour as the camera's white
balance leaves it, and the camera's tone curve with a soft shoulder instead of hard clipping.
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.colour import white_balance_gains
from handsim.world.scenario import Lighting

#: Mains lighting at 50 Hz flickers at 100 Hz; sampled at 30 fps it beats at |100 - 3*30| = 10 Hz.
FLICKER_BEAT_HZ = 10.0
#: Auto-exposure drift: a random walk smoothed over this many seconds.
DRIFT_TIME_S = 2.0
#: Tone curve: values above the knee compress smoothly toward white (a camera's shoulder).
TONE_KNEE = 0.8


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


class LightingTimeline:
    """Per-frame gain and colour temperature; :meth:`lut` gives the frame's lookup table."""

    def __init__(self, lighting: Lighting, frames: int, fps: float,
                 rng: np.random.Generator) -> None:
        t = np.arange(frames) / fps
        ramp = smoothstep((np.arange(frames) / max(frames - 1, 1) - lighting.change_span[0])
                          / max(lighting.change_span[1] - lighting.change_span[0], 1e-9))
        g1 = lighting.gain if lighting.gain_end is None else lighting.gain_end
        k1 = lighting.temperature_k if lighting.temperature_end_k is None \
            else lighting.temperature_end_k
        drift = _smooth_walk(frames, int(DRIFT_TIME_S * fps), rng)
        flicker = np.sin(2 * math.pi * FLICKER_BEAT_HZ * t + rng.uniform(0, 2 * math.pi))
        self.gain = ((lighting.gain + (g1 - lighting.gain) * ramp)
                     * (1 + lighting.drift * drift) * (1 + lighting.flicker * flicker))
        self.temperature_k = lighting.temperature_k + (k1 - lighting.temperature_k) * ramp
        self._levels = np.arange(256, dtype=np.float64) / 255.0
        self._white: dict[float, np.ndarray] = {}

    def gains(self, frame: int) -> np.ndarray:
        """(3,) RGB multipliers of frame ``frame``."""
        k = float(self.temperature_k[frame])
        if k not in self._white:  # one value for most clips: the light's colour is constant
            self._white[k] = white_balance_gains(k)
        return self.gain[frame] * self._white[k]

    def lut(self, frame: int) -> np.ndarray:
        """(1, 256, 3) uint8 table for ``cv2.LUT`` on an RGB frame."""
        v = self._levels[:, None] * self.gains(frame)[None, :]
        over = v > TONE_KNEE
        span = 1 - TONE_KNEE
        v[over] = TONE_KNEE + span * (1 - np.exp(-(v[over] - TONE_KNEE) / span))
        return np.round(v * 255).astype(np.uint8)[None]


def _smooth_walk(n: int, width: int, rng: np.random.Generator) -> np.ndarray:
    """A zero-mean random signal in about [-1, 1], smooth over ``width`` samples."""
    steps = rng.normal(0, 1, n + width)
    kernel = np.hanning(max(width, 3))
    walk = np.convolve(steps, kernel / kernel.sum(), mode="same")[:n]
    return walk / max(float(np.abs(walk).max()), 1e-9)
