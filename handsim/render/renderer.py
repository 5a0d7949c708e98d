"""Frames: the still layers composed once, the moving arm and hand drawn every frame.

Per frame the still layers with the head at its offset are copied (:mod:`~handsim.render.static`),
the arm and hand are drawn over them (:mod:`~handsim.render.arm`), then the frame is mapped
by the picture's gains (the room's light as the camera's exposure, gain and white balance make it:
:mod:`handsim.world.exposure`) and gets sensor noise, more of it the higher the camera's gain
(:mod:`~handsim.render.sensor`).

Over a plate (:mod:`~handsim.io.plate`) the still layers are the plate's frame, which keeps
its own camera's exposure, noise and compression: the arm and hand take the plate's exposure
and white balance near the face, then its noise level and the scenario's compression, on their
own pixels only. The scenario's lighting timeline does not apply: the plate's light is real.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from handsim.io.plate import Plate
from handsim.render import sensor, skin
from handsim.render.arm import ArmLayer, LayerTruth
from handsim.render.labels import FACE_SKIN, HAND, OTHER_HAND
from handsim.render.lens import Lens
from handsim.render.occlusion import merged_cover, occlude
from handsim.render.static import StaticLayers
from handsim.world.scene import Scene


class PlateBackdrop:
    """A plate as the still layers: the frame it shows now, labelled face in the face box."""

    def __init__(self, plate: Plate) -> None:
        self.plate = plate
        self.show(0)

    def show(self, index: int, frame: np.ndarray | None = None,
             face: np.ndarray | None = None) -> None:
        """Show plate frame ``index``, or a given ``frame`` and ``face`` box (a live camera's)."""
        self.rgb = self.plate.frames[index] if frame is None else frame
        self.face = self.plate.track.faces[index] if face is None else np.asarray(face, float)

    def labels(self, x0: int, y0: int, x1: int, y1: int) -> np.ndarray:
        """Labels in [x0, x1) x [y0, y1): face inside the face box, background elsewhere."""
        out = np.zeros((y1 - y0, x1 - x0), np.uint8)
        fx, fy, fw, fh = (int(round(v)) for v in self.face)
        ix0, iy0 = max(fx, x0) - x0, max(fy, y0) - y0
        ix1, iy1 = min(fx + fw, x1) - x0, min(fy + fh, y1) - y0
        if ix1 > ix0 and iy1 > iy0:
            out[iy0:iy1, ix0:ix1] = FACE_SKIN
        return out


class Renderer:
    """Draws the frames of one episode of a :class:`~handsim.world.scene.Scene`."""

    def __init__(self, scene: Scene, rng: np.random.Generator, plate: Plate | None = None
                 ) -> None:
        sc = scene.scenario
        self.scene = scene
        self.height, self.width = scene.camera.height, scene.camera.width
        tone = skin.draw_tone(sc.person.skin_rgb, rng)
        self.backdrop = PlateBackdrop(plate) if plate is not None else None
        own = plate is not None and sc.scene.plate_skin  # the plate's person's own arm
        if own and plate.skin_rgb is not None:
            tone = plate.skin_rgb
        k1 = sc.camera.distortion  # a plate is the real lens's picture already: only the arm's
        self.lens = Lens(k1, self.width, self.height) if k1 else None
        self.static = StaticLayers(scene, tone, rng) if plate is None else None
        if self.lens is not None and self.static is not None:
            self.lens.still(self.static)
        shirt = plate.shirt_rgb if own else None
        self.arm = ArmLayer(scene, tone, rng, shirt, self.lens)
        measured = None if plate is None else plate.noise_sigma  # the plate's own, if read
        sigma = sc.camera.noise_sigma if measured is None else measured
        self.noise = sensor.NoiseTile(sigma, self.height, self.width, rng)
        self.other_arm = None if scene.other is None else ArmLayer(
            scene, tone, rng, shirt, self.lens, scene.other_layout, self.arm.skin_tex)
        self.covers: list = []  # (x, y) and alpha of each layer composited in this frame
        self.other_truth: LayerTruth | None = None  # the other hand's, in this frame

    def render(self, rng: np.random.Generator, blur_px: tuple[float, float],
               live: tuple[np.ndarray, np.ndarray] | None = None
               ) -> tuple[np.ndarray, LayerTruth]:
        """The current frame of the scene (RGB uint8) and its moving layer's labels.

        ``live`` (frame, face box): over a plate, show this camera frame in place of the
        plate's own (``handtrack track --augment``).
        """
        if self.backdrop is not None:
            return self._over_plate(rng, blur_px, live)
        sc = self.scene
        offset = sc.head_offset_px()
        frame = self.static.frame(offset)
        truth = self._arms(frame, blur_px, offset)
        cv2.transform(frame, np.diag(sc.picture_gains()).astype(np.float32), dst=frame)
        # Shot noise at a given output level grows as the square root of the gain behind it.
        self.noise.apply(frame, rng, scale=math.sqrt(sc.camera_state()[1]))
        q = sc.scenario.camera.jpeg_quality
        return (sensor.jpeg(frame, q) if q else frame), truth

    def _over_plate(self, rng, blur_px, live) -> tuple[np.ndarray, LayerTruth]:
        sc, bd = self.scene, self.backdrop
        k = sc.plate_frame()
        bd.show(k, *(live or (None, None)))
        frame = bd.rgb.copy()
        truth = self._arms(frame, blur_px, (0, 0), bd.plate.gains[k] if live is None else None)
        cover = merged_cover(self.covers)  # both hands' layers at once, where there are two
        if cover is not None:
            self.noise.apply(frame, rng, cover)
            if sc.scenario.camera.jpeg_quality:
                sensor.jpeg_cover(frame, sc.scenario.camera.jpeg_quality, cover)
        return frame, truth

    def _arms(self, frame, blur_px, offset, gains=None) -> LayerTruth:
        """The target's arm and hand drawn into ``frame``, and the other's in depth order
        (``scene.hand = false``: neither); the target's truth (the other's:
        :attr:`other_truth`), each without what the layer in front of it hides."""
        sc = self.scene
        self.covers, self.other_truth = [], None
        if not sc.scenario.scene.hand:
            if sc.other is not None:
                self.other_truth = self._unseen(sc.other.pose, offset)
            return self._unseen(sc.pose, offset)
        if self.other_arm is None:
            return self._draw(self.arm, frame, sc.pose, blur_px, offset, gains)
        other_blur = tuple(sc.image_velocity(sc.other) * sc.camera_state()[0])
        layers = ((self.arm, sc.pose, blur_px), (self.other_arm, sc.other.pose, other_blur))
        back, front = (0, 1) if sc.other_in_front else (1, 0)  # drawn back to front
        drawn = {}
        for k in (back, front):
            arm, pose, blur = layers[k]
            drawn[k] = self._draw(arm, frame, pose, blur, offset, gains)
        drawn[back] = occlude(drawn[back], drawn[front])
        self.other_truth = drawn[1]
        return drawn[0]

    def _draw(self, arm: ArmLayer, frame, pose, blur_px, offset, gains) -> LayerTruth:
        truth = arm.draw(frame, pose, blur_px, offset, gains)
        self.covers.append(arm.cover)
        return truth

    def _unseen(self, pose, offset) -> LayerTruth:
        """An empty layer with the keypoints where the hand would have been drawn."""
        sc = self.scene
        keypoints = sc.camera.project(pose.keypoints(), sc.layout.hand_depth_m)
        if self.lens is not None:
            keypoints = self.lens.points(keypoints)
        empty = np.zeros((1, 1), np.uint8)
        return LayerTruth((0, 0), empty, offset, keypoints, empty)

    def background_crop(self, head_offset: tuple[int, int], x0: int, y0: int, x1: int,
                        y1: int) -> np.ndarray:
        """Labels of the still layers in the box [x0, x1) x [y0, y1), head at its offset (over
        a plate: of the plate frame shown now)."""
        if self.backdrop is not None:
            return self.backdrop.labels(x0, y0, x1, y1)
        return self.static.labels(head_offset, x0, y0, x1, y1)

    def label_image(self, truth: LayerTruth, other: LayerTruth | None = None) -> np.ndarray:
        """(H, W) uint8 labels of the whole frame (see :mod:`handsim.render.ground_truth`):
        the still layers, the target's layer and the ``other`` hand's (its hand as
        OTHER_HAND), each already cleared where the other covers it."""
        label = self.background_crop(truth.head_offset, 0, 0, self.width, self.height)
        for layer, hand in ((truth, HAND), (other, OTHER_HAND)):
            if layer is None:
                continue
            ox, oy = layer.origin
            h, w = layer.label.shape
            X0, Y0 = max(ox, 0), max(oy, 0)
            X1, Y1 = min(ox + w, self.width), min(oy + h, self.height)
            if X1 > X0 and Y1 > Y0:
                src = layer.label[Y0 - oy:Y1 - oy, X0 - ox:X1 - ox]
                if hand != HAND:
                    src = np.where(src == HAND, np.uint8(hand), src)
                np.copyto(label[Y0:Y1, X0:X1], src, where=src > 0)
        return label


__all__ = ["Renderer", "LayerTruth", "PlateBackdrop"]
