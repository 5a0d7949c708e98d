"""Block statistics of a frame, the same for a real camera's and a drawn one: how flat its 8x8
blocks are and how much they change from one frame to the next (temporal noise), by grey level.

A plate's noise (:mod:`~handsim.io.plate`) and the sim-to-real gap
(:mod:`~handsim.eval.fidelity.meter`) read them; the sensor model (:mod:`handsim.render.sensor`)
is fitted to what they read on real clips.
"""

from __future__ import annotations

import numpy as np

#: Measuring noise: temporal change in still (mean change under STILL_DN, std under
#: NOISE_MAX_DN), flat (spatial spread under FLAT_DN) blocks, by grey level.
NOISE_BLOCK, STILL_DN, NOISE_MAX_DN = 8, 0.5, 6.0
FLAT_DN = 4.0
NOISE_BINS = (("dark", 0, 80), ("mid", 80, 160), ("bright", 160, 256))


def _blocks(gray: np.ndarray) -> np.ndarray:
    """``gray``'s whole NOISE_BLOCK x NOISE_BLOCK blocks as float32 (rows, b, cols, b)."""
    b = NOISE_BLOCK
    h, w = (gray.shape[0] // b) * b, (gray.shape[1] // b) * b
    return gray[:h, :w].astype(np.float32).reshape(h // b, b, w // b, b)


def block_spread(gray: np.ndarray) -> np.ndarray:
    """(rows, cols) grey-level std [DN] of each whole block of ``gray``: under FLAT_DN, flat."""
    return _blocks(gray).std(axis=(1, 3))


def temporal_noise(before: np.ndarray, after: np.ndarray) -> dict[str, float]:
    """Median temporal noise [DN] of the still blocks of two grey frames, by grey level."""
    blocks = _blocks(before)
    d = _blocks(after) - blocks
    level = blocks.mean(axis=(1, 3))
    std = d.std(axis=(1, 3)) / np.sqrt(2.0)
    # Still and flat: a textured block that shifts a little would read its texture as noise.
    still = ((np.abs(d.mean(axis=(1, 3))) < STILL_DN) & (std < NOISE_MAX_DN)
             & (blocks.std(axis=(1, 3)) < FLAT_DN))
    out = {}
    for name, lo, hi in NOISE_BINS:
        sel = still & (level >= lo) & (level < hi)
        if sel.any():
            out[name] = float(np.median(std[sel]))
    return out
