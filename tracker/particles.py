"""Particle-filter steps shared by MSEPF and the guided flock: resampling, as pure functions."""

from __future__ import annotations

import numpy as np


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Indices of a systematic resampling of normalised ``weights`` (one uniform draw)."""
    n = len(weights)
    positions = (rng.random() + np.arange(n)) / n
    return np.minimum(np.searchsorted(np.cumsum(weights), positions), n - 1)


def drift(pos: np.ndarray, vel: np.ndarray, position_sd: float, velocity_sd: float,
          damping: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Constant-velocity prediction of (P, 2) positions and velocities [px, px/frame]: each
    position moves by its velocity plus Gaussian noise of ``position_sd``; each velocity is
    damped by ``damping`` plus noise of ``velocity_sd`` (the position noise is drawn first)."""
    n = len(pos)
    pos = pos + (vel + rng.normal(0, position_sd, (n, 2)))
    vel = damping * vel + rng.normal(0, velocity_sd, (n, 2))
    return pos, vel


def weights(rho: np.ndarray, sharpness: float) -> np.ndarray:
    """Normalised weights exp(-sharpness x (1 - rho)) of windows with mean likelihood rho."""
    w = np.exp(-sharpness * (1 - np.asarray(rho, float)))
    return w / w.sum()
