"""cv2's fixed-point coordinates: the sub-pixel precision every drawing call here uses."""

from __future__ import annotations

import numpy as np

SHIFT = 4  # sub-pixel bits for cv2 drawing


def fix(points) -> np.ndarray:
    """Float pixel coordinates to cv2's fixed point with ``SHIFT`` fractional bits."""
    return np.round(np.asarray(points, np.float64) * (1 << SHIFT)).astype(np.int32)
