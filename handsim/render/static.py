"""The still part of a frame, drawn once per episode: background, bystanders, torso, head.

Layers, back to front: background (office or photo), a second person, a skin-coloured object,
the user's torso; the head is a sprite that sways over them, pasted at its per-frame offset
(cached per offset: the sway takes few distinct whole-pixel values).
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.render import background, person, skin, textures
from handsim.render.labels import CLOTHING, OTHER_SKIN
from handsim.world.scenario import Person
from handsim.world.scene import Scene

#: A second person in the background stands this far from the camera [m].
SECOND_PERSON_DEPTH_M = 2.4
#: The skin-coloured object: colours (sRGB) and size [m] at the user's depth.
OBJECTS = {"wood": (196, 146, 98), "cardboard": (190, 150, 105)}
OBJECT_SIZE_M = (0.16, 0.2)


class StaticLayers:
    """The episode's still layers (RGB and labels) and the head sprite over them."""

    def __init__(self, scene: Scene, tone: np.ndarray, rng: np.random.Generator) -> None:
        sc = scene.scenario
        self.scene = scene
        self.tone = tone
        self.height, self.width = scene.camera.height, scene.camera.width
        light = scene.light_direction()
        self.base, self.base_label = self._static_layers(rng)
        self.head = (person.draw_head(sc.person, tone, scene.layout.body_scale, light, rng)
                     if sc.scene.face else None)
        self.head_at = tuple(int(round(v)) for v in scene.layout.face_px)
        self._head_cache: dict[tuple[int, int], tuple] = {}

    def _static_layers(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        sc, lay = self.scene.scenario, self.scene.layout
        h, w = self.height, self.width
        bg = sc.scene.background
        rgb = (background.office(h, w, sc.scene.clutter, rng) if bg == "office"
               else background.photo(bg.split(":", 1)[1], h, w))
        label = np.zeros((h, w), np.uint8)
        if sc.scene.second_person:
            self._second_person(rgb, label, rng)
        if sc.scene.skin_object != "none":
            self._skin_object(rgb, label, sc.scene.skin_object, rng)
        if sc.scene.face:
            person.draw_torso(rgb, label, sc.person, self.tone, lay.face_px, lay.body_scale,
                              "short" if sc.sleeve_fraction < 0.5 else "long",
                              self.scene.light_direction(), rng)
        return rgb, label

    def _second_person(self, rgb, label, rng) -> None:
        """A colleague further back, beside the user (the paper's Figure 2)."""
        cam, lay = self.scene.camera, self.scene.layout
        other = Person(name="colleague", sex="male", skin_rgb=(188, 138, 112),
                       hair_rgb=(30, 25, 22), shirt_rgb=tuple(int(v) for v in
                                                               rng.integers(40, 200, 3)))
        s = cam.scale(SECOND_PERSON_DEPTH_M)
        side = 1 if lay.face_px[0] < self.width / 2 else -1
        face = (lay.face_px[0] + side * rng.uniform(0.3, 0.36) * self.width,
                lay.face_px[1] + rng.uniform(-10, 20))
        tone = skin.draw_tone(other.skin_rgb, rng)
        person.draw_torso(rgb, label, other, tone, face, s, "short", self.scene.light_direction(),
                          rng, skin_value=OTHER_SKIN, arm_value=OTHER_SKIN)
        head = person.draw_head(other, tone, s, self.scene.light_direction(), rng,
                                skin_value=OTHER_SKIN)
        person.paste_sprite(rgb, label, head, tuple(int(v) for v in face))

    def _skin_object(self, rgb, label, kind, rng) -> None:
        """A wood board or cardboard box on the far side of the face, at about hand height."""
        lay = self.scene.layout
        s = lay.body_scale
        w, h = (int(v * s) for v in OBJECT_SIZE_M)
        side = 1 if rng.random() < 0.5 else -1
        x0 = int(lay.face_px[0] + side * rng.uniform(0.2, 0.26) * s - w / 2)
        y0 = int(lay.face_px[1] + rng.uniform(0.0, 0.1) * s)
        x0, y0 = np.clip(x0, 0, self.width - w), np.clip(y0, 0, self.height - h)
        patch = np.empty((h, w, 3), np.uint8)
        patch[...] = OBJECTS[kind]
        tex = textures.wood(h, w, rng) if kind == "wood" else textures.fabric(h, w, rng, 0.06)
        textures.apply(patch, tex)
        cv2.rectangle(patch, (0, 0), (w - 1, h - 1), tuple(int(v * 0.7) for v in OBJECTS[kind]),
                      2)
        rgb[y0:y0 + h, x0:x0 + w] = patch
        label[y0:y0 + h, x0:x0 + w] = CLOTHING

    def head_roi(self, offset: tuple[int, int]):
        """Base with the head at ``offset``, for the head's box: (slice, rgb, label), cached."""
        if self.head is None:  # no user drawn (scene.face = false)
            sl = np.s_[0:0, 0:0]
            return sl, self.base[sl], self.base_label[sl]
        if offset not in self._head_cache:
            hh, hw = self.head.label.shape
            x0 = self.head_at[0] + offset[0] - self.head.origin[0]
            y0 = self.head_at[1] + offset[1] - self.head.origin[1]
            X0, Y0 = max(x0, 0), max(y0, 0)
            X1, Y1 = min(x0 + hw, self.width), min(y0 + hh, self.height)
            sl = np.s_[Y0:Y1, X0:X1]
            rgb, lab = self.base[sl].copy(), self.base_label[sl].copy()
            person.paste_sprite(rgb, lab, self.head, (self.head_at[0] + offset[0] - X0,
                                                      self.head_at[1] + offset[1] - Y0))
            self._head_cache[offset] = (sl, rgb, lab)
        return self._head_cache[offset]

    def labels(self, head_offset: tuple[int, int], x0: int, y0: int, x1: int,
                        y1: int) -> np.ndarray:
        """Labels of the static layers in the box [x0, x1) x [y0, y1), head at its offset."""
        sl, _, head_label = self.head_roi(head_offset)
        out = self.base_label[y0:y1, x0:x1].copy()
        hy0, hx0 = sl[0].start, sl[1].start
        ix0, iy0 = max(x0, hx0), max(y0, hy0)
        ix1, iy1 = min(x1, hx0 + head_label.shape[1]), min(y1, hy0 + head_label.shape[0])
        if ix1 > ix0 and iy1 > iy0:
            out[iy0 - y0:iy1 - y0, ix0 - x0:ix1 - x0] = head_label[iy0 - hy0:iy1 - hy0,
                                                                   ix0 - hx0:ix1 - hx0]
        return out
