"""cv2's fixed-point coordinates: the sub-pixel precision every drawing call here uses."""

from __future__ import annotations

import numpy as np

SHIFT = 4  # sub-pixel bits for cv2 drawing
ONE = 1 << SHIFT  # one pixel in cv2's fixed point


def fix(points) -> np.ndarray:
    """Float pixel coordinates to cv2's fixed point with ``SHIFT`` fractional bits."""
    return np.round(np.asarray(points, np.float64) * ONE).astype(np.int32)


def fix_length(length: float) -> int:
    """A length in pixels (a radius, an ellipse axis) to cv2's fixed point, truncated."""
    return int(length * ONE)
