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


# -- Radial lens distortion --------------------------------------------------------------------
# One coefficient k1 over the half-diagonal R: a point at r = |p - c| / R from the principal
# point c in the pinhole's image is seen at r' = r (1 + k1 r^2), on the same ray through c
# (OpenCV's k1 term, measured in R instead of the focal length: see :func:`opencv_k1`).
# Negative k1 is a wide-angle webcam's barrel. For k1 < 0, r' peaks at the fold radius
# r_f = 1 / sqrt(-3 k1) (r' = 2/3 r_f there): points beyond it are seen at the fold, and an image
# point past 2/3 r_f (the frame's corners once k1 < -0.148) sees the fold's ray.


def half_diagonal(width: int = FRAME_W, height: int = FRAME_H) -> float:
    """The distortion's unit radius [px]: centre to corner."""
    return math.hypot(width / 2, height / 2)


def fold_radius(k1: float) -> float:
    """Pinhole radius [half-diagonals] beyond which barrel distortion stops moving points
    outward (infinite for k1 >= 0)."""
    return 1 / math.sqrt(-3 * k1) if k1 < 0 else math.inf


def distort(uv_px: np.ndarray, k1: float, width: int = FRAME_W, height: int = FRAME_H
            ) -> np.ndarray:
    """(N, 2) pinhole pixels to where the lens shows them: r' = r (1 + k1 r^2)."""
    c = np.array([width / 2, height / 2])
    unit = half_diagonal(width, height)
    d = (np.asarray(uv_px, dtype=np.float64) - c) / unit
    r = np.hypot(d[..., 0], d[..., 1])
    r_eff = np.minimum(r, fold_radius(k1))
    gain = np.divide(r_eff * (1 + k1 * r_eff ** 2), r, out=np.ones_like(r), where=r > 0)
    return c + d * unit * gain[..., None]


def undistort(uv_px: np.ndarray, k1: float, width: int = FRAME_W, height: int = FRAME_H
              ) -> np.ndarray:
    """Inverse of :func:`distort`: (N, 2) pixels as the lens shows them to the pinhole's."""
    c = np.array([width / 2, height / 2])
    unit = half_diagonal(width, height)
    d = (np.asarray(uv_px, dtype=np.float64) - c) / unit
    if k1 == 0:
        return np.asarray(uv_px, dtype=np.float64).copy()
    r1 = np.hypot(d[..., 0], d[..., 1])
    gain = np.divide(pinhole_radius(r1, k1), r1, out=np.ones_like(r1), where=r1 > 0)
    return c + d * unit * gain[..., None]


def pinhole_radius(seen: np.ndarray, k1: float) -> np.ndarray:
    """The pinhole radius r whose image lies at radius ``seen`` = r (1 + k1 r^2) [half-diagonals]
    (the dtype kept): the root on the branch through 0, in closed form. With
    rho = 1 / sqrt(3 |k1|), r = 2 rho sinh(asinh(1.5 r' / rho) / 3) for k1 > 0 and
    r = 2 rho sin(asin(1.5 r' / rho) / 3) for k1 < 0 (the fold, r = rho, past its reach)."""
    if k1 == 0:
        return seen.copy()
    rho = seen.dtype.type(1 / math.sqrt(3 * abs(k1)))
    x = seen * (1.5 / rho)
    if k1 > 0:
        return (2 * rho) * np.sinh(np.arcsinh(x) / 3)
    return (2 * rho) * np.sin(np.arcsin(np.minimum(x, 1)) / 3)


def distortion_gain(uv_px: np.ndarray, k1: float, width: int = FRAME_W, height: int = FRAME_H
                    ) -> np.ndarray:
    """(N,) linear magnification the lens gives a small shape at each pinhole pixel: the
    geometric mean of the radial (1 + 3 k1 r^2) and tangential (1 + k1 r^2) ones (at the fold
    and past it, the tangential one alone)."""
    c = np.array([width / 2, height / 2])
    d = (np.asarray(uv_px, dtype=np.float64) - c) / half_diagonal(width, height)
    r2 = np.minimum(d[..., 0] ** 2 + d[..., 1] ** 2, fold_radius(k1) ** 2)
    radial = 1 + 3 * k1 * r2
    tangential = 1 + k1 * r2
    return np.where(radial > 0, np.sqrt(np.maximum(radial, 0) * tangential), tangential)


def opencv_k1(k1: float, focal_px: float, width: int = FRAME_W, height: int = FRAME_H) -> float:
    """The same distortion as OpenCV's k1 (radii in focal lengths, ``distCoeffs`` = (k1, 0, 0,
    0)) for a camera of focal length ``focal_px``."""
    return k1 * (focal_px / half_diagonal(width, height)) ** 2
