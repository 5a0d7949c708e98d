"""The room's light over a clip: its level (relative to nominal), colour temperature and flicker,
frame by frame. What the camera makes of it (exposure, gain, white balance) is
:mod:`handsim.world.exposure`; the frame, composed under neutral light, is multiplied by the
result per channel.
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.settings import Lighting

#: Mains lighting at 50 Hz flickers at 100 Hz; sampled at 30 fps it beats at |100 - 3*30| = 10 Hz.
FLICKER_BEAT_HZ = 10.0
#: The room's light wanders (daylight, other lamps): a random walk smoothed over this many
#: seconds.
DRIFT_TIME_S = 2.0


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


class LightingTimeline:
    """Per-frame light level ``gain`` (1 = nominal) and colour ``temperature_k``."""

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


def _smooth_walk(n: int, width: int, rng: np.random.Generator) -> np.ndarray:
    """A zero-mean random signal in about [-1, 1], smooth over ``width`` samples."""
    steps = rng.normal(0, 1, n + width)
    kernel = np.hanning(max(width, 3))
    walk = np.convolve(steps, kernel / kernel.sum(), mode="same")[:n]
    return walk / max(float(np.abs(walk).max()), 1e-9)
