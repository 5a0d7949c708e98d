"""The still part of a frame, drawn once per episode: background, bystanders, torso, head.

Layers, back to front: background (office or photo), a second person, a skin-coloured object,
the user's torso; the head is a sprite that sways over them, pasted at its per-frame offset
(cached per offset: the sway takes few distinct whole-pixel values). A walking second person
(:mod:`~handsim.render.bystander`) is a sprite too, pasted between the room and what stands in
front of them (object, torso, head): each frame recomposes only the walker's box, from the room
behind them and the front layers kept as premultiplied colour and coverage.
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.render import background, bystander, person, textures
from handsim.render.bystander import paste_label
from handsim.render.labels import CLOTHING, OTHER_SKIN
from handsim.world.lighting import key_over_room
from handsim.world.scene import Scene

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
        self.key = key_over_room(sc.lighting)  # the mixed light's colour over shaded skin
        self.walker: bystander.Walker | None = None
        self.back: np.ndarray | None = None  # with a walker: the room behind them
        self.front: tuple[np.ndarray, np.ndarray] | None = None  # and what stands before them
        self.base, self.base_label = self._static_layers(rng)
        self.head = (person.draw_head(sc.person, tone, scene.layout.body_scale, light, rng,
                                      key=self.key) if sc.scene.face else None)
        self.head_at = tuple(int(round(v)) for v in scene.layout.face_px)
        self._head_cache: dict[tuple[int, int], tuple] = {}

    def _static_layers(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        sc = self.scene.scenario
        h, w = self.height, self.width
        bg = sc.scene.background
        rgb = (background.office(h, w, sc.scene.clutter, rng, sc.scene.wall_rgb, bg == "office")
               if bg in ("office", "plain") else background.photo(bg.split(":", 1)[1], h, w))
        label = np.zeros((h, w), np.uint8)
        if sc.scene.second_person and sc.scene.second_person_speed_mps > 0:
            self.walker = bystander.Walker(self.scene, rng)
        elif sc.scene.second_person:
            self._second_person(rgb, label, rng)
        if self.walker is None:
            self._front(rgb, label, rng)
            return rgb, label
        self.back = rgb
        self.front = bystander.matte(lambda canvas, r: self._front(canvas, label, r), rgb.shape,
                                     rng)
        base = rgb.copy()
        person.composite(base, *self.front)
        return base, label

    def _front(self, rgb, label, rng) -> None:
        """What stands before a second person: the skin-coloured object, the user's torso."""
        sc, lay = self.scene.scenario, self.scene.layout
        if sc.scene.skin_object != "none":
            self._skin_object(rgb, label, sc.scene.skin_object, rng)
        if sc.scene.face:
            person.draw_torso(rgb, label, sc.person, self.tone, lay.face_px, lay.body_scale,
                              "short" if sc.sleeve_fraction < 0.5 else "long",
                              self.scene.light_direction(), rng, key=self.key)

    def _second_person(self, rgb, label, rng) -> None:
        """A colleague further back, beside the user (the paper's Figure 2), standing."""
        other, face, tone, s = bystander.colleague(self.scene, rng)
        person.draw_torso(rgb, label, other, tone, face, s, "short", self.scene.light_direction(),
                          rng, skin_value=OTHER_SKIN, arm_value=OTHER_SKIN, key=self.key)
        head = person.draw_head(other, tone, s, self.scene.light_direction(), rng,
                                skin_value=OTHER_SKIN, key=self.key)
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

    def frame(self, head_offset: tuple[int, int]) -> np.ndarray:
        """The still layers of the scene's current frame, as a new image: the head at
        ``head_offset``, a walker where their walk puts them, behind the user."""
        sl, head_rgb, _ = self.head_roi(head_offset)
        out = self.base.copy()
        out[sl] = head_rgb
        box = None if self.walker is None else self.walker.box(self.scene.frame)
        if box is not None:
            x0, y0, x1, y1 = box
            tile = self.back[y0:y1, x0:x1].copy()
            self.walker.draw(tile, (x0, y0), self.scene.frame, self.scene.camera_state()[0])
            person.composite(tile, self.front[0][y0:y1, x0:x1], self.front[1][y0:y1, x0:x1])
            if self.head is not None:
                person.paste_sprite(tile, None, self.head, (self.head_at[0] + head_offset[0] - x0,
                                                            self.head_at[1] + head_offset[1] - y0))
            out[y0:y1, x0:x1] = tile
        return out

    def labels(self, head_offset: tuple[int, int], x0: int, y0: int, x1: int,
               y1: int) -> np.ndarray:
        """Labels of the still layers in the box [x0, x1) x [y0, y1) of the scene's current
        frame, head at its offset."""
        out = self.base_label[y0:y1, x0:x1].copy()
        if self.walker is not None:
            self.walker.label_into(out, (x0, y0), self.scene.frame)
        if self.head is not None:
            paste_label(out, (x0, y0), self.head.label,
                        (self.head_at[0] + head_offset[0] - self.head.origin[0],
                         self.head_at[1] + head_offset[1] - self.head.origin[1]))
        return out
