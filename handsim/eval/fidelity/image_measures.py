"""Measures of one picture's region, for the sim-to-real gap
(:mod:`~handsim.eval.fidelity.meter`): its colour,
its motion blur and its fine grain.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Fine grain: what is left of the grey after a Gaussian blur of this sigma [px] (pores,
#: sensor noise, compression), read as a robust std (1.4826 x the median absolute deviation,
#: so that a region's few edges, a finger's outline or a crease, do not count).
GRAIN_SIGMA, MAD_TO_STD = 1.5, 1.4826


def chroma(rgb: np.ndarray) -> tuple[float, float, float]:
    """Mean r, mean g and the std of r of an (h, w, 3) RGB crop."""
    px = rgb.reshape(-1, 3).astype(np.float64)
    s = np.maximum(px.sum(1), 1.0)
    r, g = px[:, 0] / s, px[:, 1] / s
    return float(r.mean()), float(g.mean()), float(r.std())


def blur_length(gray: np.ndarray, direction: np.ndarray) -> float:
    """Blur length [px] along unit ``direction`` from the gradient std along and across it."""
    g = gray.astype(np.float32)
    gx = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3)
    gy = cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3)
    dx, dy = direction
    along = float(np.std(gx * dx + gy * dy))
    across = float(np.std(-gx * dy + gy * dx))
    return max((across / max(along, 1e-6)) ** 2 - 1.0, 0.0)


def grain(gray: np.ndarray) -> float:
    """The fine grain [DN] of a grey crop (see GRAIN_SIGMA): skin at a webcam's resolution is
    smooth, after its denoising and compression, a drawn texture need not be."""
    g = gray.astype(np.float32)
    rest = g - cv2.GaussianBlur(g, (0, 0), GRAIN_SIGMA)
    return float(MAD_TO_STD * np.median(np.abs(rest - np.median(rest))))
