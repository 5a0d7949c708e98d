"""Frames: the static layers composed once, the moving arm and hand drawn every frame.

Per frame the still layers with the head at its offset are copied (:mod:`~handsim.render.static`),
the arm and hand are drawn over them (:mod:`~handsim.render.arm`), then the frame is mapped
through the light's colour and gain and gets sensor noise (:mod:`~handsim.render.sensor`).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from handsim.render import sensor, skin
from handsim.render.arm import ArmLayer, LayerTruth
from handsim.render.static import StaticLayers
from handsim.world.scene import Scene


class Renderer:
    """Draws the frames of one episode of a :class:`~handsim.world.scene.Scene`."""

    def __init__(self, scene: Scene, rng: np.random.Generator) -> None:
        sc = scene.scenario
        self.scene = scene
        self.height, self.width = scene.camera.height, scene.camera.width
        tone = skin.draw_tone(sc.person.skin_rgb, rng)
        self.static = StaticLayers(scene, tone, rng)
        self.arm = ArmLayer(scene, tone, rng)
        self.noise = sensor.NoiseTile(sc.camera.noise_sigma / math.sqrt(max(sc.lighting.gain,
                                                                              0.1)),
                                      self.height, self.width, rng)

    def render(self, rng: np.random.Generator, blur_px: tuple[float, float]
               ) -> tuple[np.ndarray, LayerTruth]:
        """The current frame of the scene (RGB uint8) and its moving layer's labels."""
        sc = self.scene
        offset = sc.head_offset_px()
        sl, head_rgb, _ = self.static.head_roi(offset)
        frame = self.static.base.copy()
        frame[sl] = head_rgb
        truth = self.arm.draw(frame, sc.pose, blur_px, offset)
        m = np.diag(sc.lighting.gains(min(sc.frame, sc.last_frame))).astype(np.float32)
        cv2.transform(frame, m, dst=frame)
        self.noise.apply(frame, rng)
        q = sc.scenario.camera.jpeg_quality
        return (sensor.jpeg(frame, q) if q else frame), truth

    def background_crop(self, head_offset: tuple[int, int], x0: int, y0: int, x1: int,
                        y1: int) -> np.ndarray:
        """Labels of the static layers in the box [x0, x1) x [y0, y1), head at its offset."""
        return self.static.labels(head_offset, x0, y0, x1, y1)

    def label_image(self, truth: LayerTruth) -> np.ndarray:
        """(H, W) uint8 labels of the whole frame (see :mod:`handsim.render.truth`)."""
        label = self.background_crop(truth.head_offset, 0, 0, self.width, self.height)
        ox, oy = truth.origin
        h, w = truth.label.shape
        X0, Y0 = max(ox, 0), max(oy, 0)
        X1, Y1 = min(ox + w, self.width), min(oy + h, self.height)
        if X1 > X0 and Y1 > Y0:
            src = truth.label[Y0 - oy:Y1 - oy, X0 - ox:X1 - ox]
            np.copyto(label[Y0:Y1, X0:X1], src, where=src > 0)
        return label


__all__ = ["Renderer", "LayerTruth"]
