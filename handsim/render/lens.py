"""The webcam's lens on what is drawn: its radial distortion (:mod:`handsim.world.camera`).

What moves is distorted as geometry, before it is drawn: every outline vertex, joint and
keypoint of the arm and hand goes through :func:`~handsim.world.camera.distort`, so the hard
labels drawn with the same primitives stay exactly where the picture shows the hand. What stays
still (room, bystanders, torso, and the head sprite about its place) is resampled once per
episode with ``cv2.remap``, its labels nearest-neighbour, so each pixel's label is the label of
the pixel the picture shows there. A barrel lens shows more than the pinhole's frame: those
pixels are the frame's edge mirrored (the room goes on), and past the fold
(:func:`~handsim.world.camera.fold_radius`) the fold's ray.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from handsim.render.person import Sprite
from handsim.world.camera import distort, distortion_gain, half_diagonal, pinhole_radius

#: Spacing [px] of the points along a sprite's edges whose images bound the distorted sprite.
EDGE_STEP_PX = 4
#: Whole pixels added round a distorted sprite's box (its linear resampling's reach).
SPRITE_PAD_PX = 2


class Lens:
    """Radial distortion ``k1`` (over the half-diagonal) of a ``width`` x ``height`` camera."""

    def __init__(self, k1: float, width: int, height: int) -> None:
        self.k1, self.width, self.height = k1, width, height
        self._maps: tuple[np.ndarray, np.ndarray] | None = None

    def points(self, uv_px: np.ndarray) -> np.ndarray:
        """(N, 2) pinhole pixels to where the lens shows them."""
        return distort(uv_px, self.k1, self.width, self.height)

    def gain(self, uv_px: np.ndarray) -> np.ndarray:
        """(N,) the lens's linear magnification of a small shape at each pinhole pixel."""
        return distortion_gain(uv_px, self.k1, self.width, self.height)

    def image(self, img: np.ndarray, labels: bool = False) -> np.ndarray:
        """A whole pinhole frame as the lens shows it (``labels``: nearest-neighbour)."""
        if self._maps is None:
            self._maps = self._sources(0, 0, self.width, self.height)
        return _remap(img, self._maps, labels, cv2.BORDER_REFLECT_101)

    def sprite(self, sprite: Sprite, at: tuple[int, int]) -> Sprite:
        """``sprite`` (anchored at pixel ``at`` of the frame) as the lens shows it there, still
        anchored at ``at``: for a sprite that moves a few pixels about ``at`` (a head's sway)."""
        h, w = sprite.label.shape
        x0, y0 = at[0] - sprite.origin[0], at[1] - sprite.origin[1]
        nx, ny = max(2, math.ceil(w / EDGE_STEP_PX) + 1), max(2, math.ceil(h / EDGE_STEP_PX) + 1)
        xs, ys = np.linspace(x0, x0 + w, nx), np.linspace(y0, y0 + h, ny)
        edge = np.concatenate([np.stack([xs, np.full(nx, y)], 1) for y in (y0, y0 + h)]
                              + [np.stack([np.full(ny, x), ys], 1) for x in (x0, x0 + w)])
        seen = self.points(edge)
        X0, Y0 = np.floor(seen.min(0)).astype(int) - SPRITE_PAD_PX
        X1, Y1 = np.ceil(seen.max(0)).astype(int) + SPRITE_PAD_PX
        mx, my = self._sources(X0, Y0, X1, Y1)
        maps = (mx - np.float32(x0), my - np.float32(y0))
        rgba = _remap(sprite.rgba, maps, False, cv2.BORDER_CONSTANT)
        label = _remap(sprite.label, maps, True, cv2.BORDER_CONSTANT)
        return Sprite(rgba, label, (int(at[0] - X0), int(at[1] - Y0)))

    def still(self, layers) -> None:
        """The episode's still layers (:class:`~handsim.render.static.StaticLayers`, before
        any frame is drawn) as the lens shows them: base picture and labels, the room behind
        and the layers before a walking second person, and the head."""
        layers.base = self.image(layers.base)
        layers.base_label = self.image(layers.base_label, labels=True)
        if layers.back is not None:
            layers.back = self.image(layers.back)
        if layers.front is not None:  # premultiplied colour and coverage resample alike
            layers.front = tuple(self.image(a) for a in layers.front)
        if layers.head is not None:
            layers.head = self.sprite(layers.head, layers.head_at)
        if layers.walker is not None:
            layers.walker.lens = self

    def _sources(self, x0: int, y0: int, x1: int, y1: int) -> tuple[np.ndarray, np.ndarray]:
        """float32 (x, y) maps: the pinhole pixel each pixel of [x0, x1) x [y0, y1) shows (the
        distortion is radial: one gain per pixel on its offset from the centre)."""
        cx, cy = np.float32(self.width / 2), np.float32(self.height / 2)
        unit = np.float32(half_diagonal(self.width, self.height))
        dx = np.arange(x0, x1, dtype=np.float32) - cx
        dy = np.arange(y0, y1, dtype=np.float32)[:, None] - cy
        seen = np.sqrt(dx * dx + dy * dy) / unit
        gain = np.divide(pinhole_radius(seen, self.k1), seen, out=np.ones_like(seen),
                         where=seen > 0)
        return cx + dx * gain, cy + dy * gain


def _remap(img: np.ndarray, maps: tuple[np.ndarray, np.ndarray], labels: bool,
           border: int) -> np.ndarray:
    return cv2.remap(img, maps[0], maps[1], cv2.INTER_NEAREST if labels else cv2.INTER_LINEAR,
                     borderMode=border, borderValue=0)
