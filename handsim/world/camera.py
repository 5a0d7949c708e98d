"""The one world-to-image transform: a pinhole webcam looking at the user.

World coordinates are metres in a frame centred on the optical axis: x to the image's right,
y up, z away from the camera. A 60 deg horizontal field of view at 640 px gives a focal length of
554 px, so an 0.185 m hand at 0.60 m is 171 px tall and at 0.85 m 121 px, the band the paper's
figures show; a 0.22 m face at 0.75 m is 163 px, about as big as the hand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Frame size of the paper's USB webcam [px].
FRAME_W, FRAME_H = 640, 480


@dataclass(frozen=True)
class Camera:
    """Pinhole camera with square pixels and the principal point at the image centre."""

    width: int = FRAME_W
    height: int = FRAME_H
    hfov_deg: float = 60.0

    @property
    def focal_px(self) -> float:
        return (self.width / 2) / math.tan(math.radians(self.hfov_deg) / 2)

    def scale(self, depth_m: float) -> float:
        """Pixels per metre on a fronto-parallel plane ``depth_m`` from the camera."""
        return self.focal_px / depth_m

    def project(self, xy_m: np.ndarray, depth_m: float) -> np.ndarray:
        """Map (N, 2) world points [m] on the plane z = ``depth_m`` to (N, 2) pixels (x, y)."""
        s = self.scale(depth_m)
        # One multiply-add: c - s * y is c + (-s) * y exactly, so this is the pinhole's map.
        return (np.asarray(xy_m, dtype=np.float64) * (s, -s)
                + (self.width / 2, self.height / 2))

    def unproject(self, uv_px: np.ndarray, depth_m: float) -> np.ndarray:
        """Inverse of :meth:`project` for pixels known to lie on the plane z = ``depth_m``."""
        s = self.scale(depth_m)
        uv = np.asarray(uv_px, dtype=np.float64)
        return np.stack([(uv[..., 0] - self.width / 2) / s, (self.height / 2 - uv[..., 1]) / s], -1)
