"""The room's light over a clip: its level (relative to nominal), colour temperature and flicker,
frame by frame. What the camera makes of it (exposure, gain, white balance) is
:mod:`handsim.world.exposure`; the frame, composed under neutral light, is multiplied by the
result per channel.

A room's light is a mix: a key light (a window, a lamp) and a fill of another colour (the
room's bounce light, a second lamp, a screen's glow). A flat surface shows the mix, which
``temperature_k`` names and the white balance reads; a rounded one (a hand, a face) is lit by
the key on the side facing it and by the fill in its shade, so its colour changes with its
shading (:func:`key_over_room`).
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.chromaticity import blackbody_rgb
from handsim.world.settings import Lighting

#: Mains lighting at 50 Hz flickers at 100 Hz; sampled at 30 fps it beats at |100 - 3*30| = 10 Hz.
FLICKER_BEAT_HZ = 10.0
#: The room's light wanders (daylight, other lamps): a random walk smoothed over this many
#: seconds.
DRIFT_TIME_S = 2.0


#: Relative luminance of linear RGB (ITU-R BT.709): a light's share is a share of luminance.
LUMA = np.array([0.2126, 0.7152, 0.0722])
#: The key light keeps at least this share of the room's light in each channel (a fill with
#: more of a channel than the whole room has leaves the key none of it).
KEY_FLOOR = 0.05


def light_rgb(temperature_k: float, tint: float = 0.0) -> np.ndarray:
    """(3,) RGB of a light of colour temperature ``temperature_k`` [K] with a green-magenta
    ``tint`` (its green times 1 - tint: positive toward magenta and purple, as LED and screen
    light can be; negative toward green, as some fluorescent tubes are), at unit luminance."""
    rgb = blackbody_rgb(temperature_k) * np.array([1.0, 1.0 - tint, 1.0])
    return rgb / float(LUMA @ rgb)


def key_over_room(lighting: Lighting) -> np.ndarray:
    """(3,) the key light's colour over the room's (the mix), per channel.

    A shaded surface's light is m times nominal (m from the shading, 1 where it is lit as a
    flat surface is); its departure from nominal is the key light's, so channel c is lit by
    1 + (m - 1) k_c of the room's light, k = key / room: all ones without a fill. The key is
    what the room's light leaves once the fill's share is taken out of it.
    """
    room = light_rgb(lighting.temperature_k)
    fill = light_rgb(lighting.fill_temperature_k, lighting.fill_tint)
    key = (room - lighting.fill * fill) / (1.0 - lighting.fill)
    return np.maximum(key, KEY_FLOOR * room) / room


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
