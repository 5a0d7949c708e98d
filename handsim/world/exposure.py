"""The webcam's automatic exposure and white balance: what it does as the room's light changes.

A webcam keeps its picture at one brightness. When the light falls it first lengthens its
exposure, up to the whole frame time (so a moving hand smears further), then raises its analogue
gain, up to ``max_gain`` (so the picture grows noisier, as sqrt(gain) for shot noise at a given
output level); when the light rises it shortens the exposure again. It does so with a lag,
``ae_time_s`` (UVC webcams settle in 0.3-1 s), and does not follow a mains flicker. Its white
balance adapts to a change of the light's colour with a lag as well, and only in part
(:data:`handsim.world.chromaticity.AWB_STRENGTH`). With ``auto_exposure = false`` the exposure and
gain stay at their nominal values and the picture darkens with the room.
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.chromaticity import AWB_STRENGTH, WHITE_POINT_K, blackbody_rgb
from handsim.world.settings import CameraConfig

#: The longest exposure: the frame time (a webcam that keeps its frame rate).
MAX_EXPOSURE = 1.0
#: The white balance settles this many times slower than the exposure (webcams adapt their
#: colour gains over a second or two).
AWB_SLOWER = 2.0


def lag(target: np.ndarray, fps: float, time_s: float) -> np.ndarray:
    """``target`` followed by a first-order lag of time constant ``time_s``, starting settled."""
    from scipy.signal import lfilter

    target = np.asarray(target, np.float64)
    k = 1.0 - math.exp(-1.0 / max(time_s * fps, 1e-9))
    return lfilter([k], [1.0, k - 1.0], target, zi=[(1.0 - k) * target[0]])[0]


def auto_exposure(light: np.ndarray, fps: float, camera: CameraConfig
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(exposure [share of the frame time], analogue gain, picture brightness) per frame for the
    room's relative ``light`` (1 = the light the nominal exposure is set for)."""
    light = np.asarray(light, np.float64)
    e0 = camera.exposure
    if not camera.auto_exposure or e0 <= 0:
        n = len(light)
        return np.full(n, e0), np.ones(n), light.copy()
    most = MAX_EXPOSURE / e0 * camera.max_gain  # the most it can make of the light
    wanted = np.clip(1.0 / np.maximum(light, 1e-6), 0.0, most)
    # Exposure is stepped in stops: the lag runs on its logarithm, alike for light up or down.
    total = np.exp(lag(np.log(np.maximum(wanted, 1e-6)), fps, camera.ae_time_s))
    exposure = np.minimum(e0 * total, MAX_EXPOSURE)
    gain = np.maximum(total * e0 / np.maximum(exposure, 1e-9), 1.0)
    return exposure, gain, light * exposure / e0 * gain


def white_balance(temperature_k: np.ndarray, fps: float, camera: CameraConfig) -> np.ndarray:
    """(N, 3) RGB gains of the light's colour as the camera shows it: the light's colour over
    the part of it the white balance has adapted to, by now."""
    k = np.asarray(temperature_k, np.float64)
    adapted = lag(k, fps, AWB_SLOWER * camera.ae_time_s) if camera.auto_exposure else k
    pairs, index = np.unique(np.stack([np.round(k), np.round(adapted)], 1), axis=0,
                             return_inverse=True)
    white = blackbody_rgb(WHITE_POINT_K)
    table = np.empty((len(pairs), 3))
    for i, (now, seen) in enumerate(pairs):  # one or two pairs for most clips
        gains = (blackbody_rgb(now) / white) / (blackbody_rgb(seen) / white) ** AWB_STRENGTH
        table[i] = gains / gains.mean()
    return table[index.reshape(-1)]
