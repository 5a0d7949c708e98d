"""The second person behind the user: who they are, and, walking, a sprite that crosses the room.

Standing (``scene.second_person_speed_mps = 0``), the second person is drawn once into the still
layers (:mod:`~handsim.render.static`). Walking, they are drawn once as a sprite from the same
draws of the episode's generator (the same person, and the rest of the scene unchanged by the
speed), and pasted every frame where :mod:`handsim.world.bystander` puts them, smeared along
their motion during the exposure as the hand is (:mod:`~handsim.render.blur`).
"""

from __future__ import annotations

import copy
import hashlib
import math
from collections.abc import Callable

import cv2
import numpy as np

from handsim.render import person, skin
from handsim.render.blur import BLUR_MIN_PX, composite_clipped, motion_blur
from handsim.render.labels import OTHER_SKIN
from handsim.world.bystander import plan_walk
from handsim.world.lighting import key_over_room
from handsim.world.scenario import Person
from handsim.world.scene import Scene

#: A second person in the background stands or walks this far from the camera [m].
SECOND_PERSON_DEPTH_M = 2.4
#: The second person's skin and hair (sRGB), and the range of their shirt's channels.
COLLEAGUE_SKIN_RGB, COLLEAGUE_HAIR_RGB = (188, 138, 112), (30, 25, 22)
SHIRT_CHANNEL_RANGE = (40, 200)
#: Where they stand beside the user: face centres this share of the frame's width apart, and
#: this much lower [px] (the paper's Figure 2).
BESIDE_SHARE, BELOW_PX = (0.3, 0.36), (-10.0, 20.0)


def colleague(scene: Scene, rng: np.random.Generator
              ) -> tuple[Person, tuple[float, float], np.ndarray, float]:
    """The second person as they stand: (person, face centre [px], skin tone, scale [px/m])."""
    cam, lay = scene.camera, scene.layout
    other = Person(name="colleague", sex="male", skin_rgb=COLLEAGUE_SKIN_RGB,
                   hair_rgb=COLLEAGUE_HAIR_RGB,
                   shirt_rgb=tuple(int(v) for v in rng.integers(*SHIRT_CHANNEL_RANGE, 3)))
    s = cam.scale(SECOND_PERSON_DEPTH_M)
    side = 1 if lay.face_px[0] < cam.width / 2 else -1  # on the side with more room
    face = (lay.face_px[0] + side * rng.uniform(*BESIDE_SHARE) * cam.width,
            lay.face_px[1] + rng.uniform(*BELOW_PX))
    return other, face, skin.draw_tone(other.skin_rgb, rng), s


def matte(draw: Callable[[np.ndarray, np.random.Generator], None], shape: tuple[int, ...],
          rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """The layer that ``draw(canvas, rng)`` composites into a canvas: (premultiplied RGB,
    coverage), both uint8.

    Drawn over black from a copy of ``rng``, then over white from ``rng`` itself (which moves
    on as one draw moves it). Over black a pixel holds the layer's premultiplied colour c; over
    white, min(255, 255 - a + c), so 255 - white + c is the coverage a in a channel below white
    and c >= a in one that reached it: their least over the channels is a, exactly wherever one
    channel stays below white (elsewhere, an edge brighter than its coverage, the dimmest c).
    """
    black = np.zeros(shape, np.uint8)
    draw(black, copy.deepcopy(rng))
    white = np.full(shape, 255, np.uint8)
    draw(white, rng)
    r, g, b = cv2.split(cv2.add(cv2.bitwise_not(white), black))
    return black, cv2.min(cv2.min(r, g), b)


def quiet_child(rng: np.random.Generator) -> np.random.Generator:
    """A generator seeded by ``rng``'s state that leaves ``rng`` as it was: draws that must not
    move the rest of the episode's draws."""
    digest = hashlib.sha256(repr(rng.bit_generator.state).encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:16], "little"))


class Walker:
    """The walking second person: a sprite drawn once (premultiplied RGB, coverage, labels)
    and the walk that places it in each frame."""

    def __init__(self, scene: Scene, rng: np.random.Generator) -> None:
        cam, sc = scene.camera, scene.scenario
        speed = sc.scene.second_person_speed_mps
        other, face, tone, s = colleague(scene, rng)
        # Room for the longest smear (a whole frame time's motion), half on each side.
        pad = int(math.ceil(speed * s / sc.camera.fps / 2)) + 2
        self.rgb, self.alpha, self.label, self.origin, extent = _sprite(
            scene, other, face, tone, s, pad, rng)
        self._smears: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.scale, self.fps, self.rest_y = s, sc.camera.fps, face[1]
        self.width, self.height = cam.width, cam.height
        self.walk = plan_walk(speed, sc.frames, self.fps, (face[0] - cam.width / 2) / s,
                              cam.width / 2 / s, extent, quiet_child(rng))
        #: The lens (:class:`~handsim.render.lens.Lens`) that moves the walker's place, or None.
        #: Its sprite is not resampled: at their depth a walker spans a small part of the frame.
        self.lens = None

    def place(self, frame: int) -> tuple[int, int] | None:
        """The anchor (face centre) [px] at ``frame``, None while no walker is on their line."""
        if not self.walk.seen(frame):
            return None
        k = min(frame, len(self.walk.x_m) - 1)
        x = self.width / 2 + self.walk.x_m[k] * self.scale
        y = self.rest_y - self.walk.lift_m[k] * self.scale
        if self.lens is not None:
            x, y = self.lens.points(np.array([[x, y]]))[0]
        return int(round(x)), int(round(y))

    def box(self, frame: int) -> tuple[int, int, int, int] | None:
        """The sprite's box (x0, y0, x1, y1) [px] in the frame at ``frame``, clipped; None where
        no part of it is in view."""
        at = self.place(frame)
        if at is None:
            return None
        x0, y0 = at[0] - self.origin[0], at[1] - self.origin[1]
        h, w = self.alpha.shape
        X0, Y0 = max(x0, 0), max(y0, 0)
        X1, Y1 = min(x0 + w, self.width), min(y0 + h, self.height)
        return (X0, Y0, X1, Y1) if X1 > X0 and Y1 > Y0 else None

    def draw(self, tile: np.ndarray, tile_at: tuple[int, int], frame: int,
             exposure: float) -> None:
        """Composite the walker at ``frame`` into ``tile`` (whose top left is ``tile_at`` in the
        frame), smeared by their motion during ``exposure`` [share of the frame time]."""
        at = self.place(frame)
        if at is None:
            return
        k = min(frame, len(self.walk.x_m) - 1)
        rgb, alpha = self._smeared(abs(self.walk.vx_mps[k]) * self.scale / self.fps * exposure)
        composite_clipped(tile, rgb, alpha, (at[0] - self.origin[0] - tile_at[0],
                                             at[1] - self.origin[1] - tile_at[1]))

    def _smeared(self, length_px: float) -> tuple[np.ndarray, np.ndarray]:
        """The sprite smeared along x by ``length_px``, to whole pixels (cached by length).

        The gait's vertical speed stays under a quarter of the walking speed, a motion the
        blur module smears along x alone (:data:`~handsim.render.blur.AXIS_TOLERANCE`); a box
        filter centred on the pixel, so the smear is centred on the frame time's place.
        """
        if length_px < BLUR_MIN_PX:
            return self.rgb, self.alpha
        n = int(round(length_px))
        if n not in self._smears:
            rgb, alpha, _ = motion_blur(self.rgb, self.alpha, float(n), 0.0)
            self._smears[n] = rgb, alpha
        return self._smears[n]

    def label_into(self, out: np.ndarray, out_at: tuple[int, int], frame: int) -> None:
        """The walker's labels at ``frame`` into ``out`` (top left at ``out_at`` in the frame)
        where nothing in front of them is labelled (``out`` is 0)."""
        at = self.place(frame)
        if at is not None:
            paste_label(out, out_at, self.label, (at[0] - self.origin[0],
                                                  at[1] - self.origin[1]), behind=True)


def _sprite(scene: Scene, other: Person, face: tuple[float, float], tone: np.ndarray, s: float,
            pad: int, rng: np.random.Generator) -> tuple:
    """The second person drawn as a sprite: (premultiplied RGB, coverage, labels, origin (face
    centre) in it [px], the body's reach left and right of the face centre [m]), with ``pad``
    empty columns each side for the smear."""
    h, w = scene.camera.height, scene.camera.width
    light, key = scene.light_direction(), key_over_room(scene.scenario.lighting)
    # Drawn centred, in the rows where they stand: walking only dips the body, so no row below
    # the frame's edge is ever needed.
    anchor = (w // 2, int(face[1]))
    label = np.zeros((h, w), np.uint8)
    rgb, alpha = matte(lambda canvas, r: person.draw_torso(
        canvas, label, other, tone, (w / 2, face[1]), s, "short", light, r,
        skin_value=OTHER_SKIN, arm_value=OTHER_SKIN, key=key), (h, w, 3), rng)
    head = person.draw_head(other, tone, s, light, rng, skin_value=OTHER_SKIN, key=key)
    person.paste_sprite(rgb, label, head, anchor)
    alpha3 = cv2.merge([alpha] * 3)  # the head's coverage over the torso's, as its colour
    ha = head.rgba[..., 3]
    person.paste_sprite(alpha3, None, person.Sprite(cv2.merge([ha] * 4), head.label,
                                                    head.origin), anchor)
    ys, xs = np.nonzero((alpha3[..., 0] > 0) | (label > 0))
    x0, x1, y0, y1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
    box, cols = np.s_[y0:y1, x0:x1], ((0, 0), (pad, pad))
    return (np.pad(rgb[box], (*cols, (0, 0))), np.pad(alpha3[box][..., 0], cols),
            np.pad(label[box], cols), (int(anchor[0] - x0 + pad), int(anchor[1] - y0)),
            ((anchor[0] - x0) / s, (x1 - anchor[0]) / s))


def paste_label(out: np.ndarray, out_at: tuple[int, int], label: np.ndarray,
                at: tuple[int, int], behind: bool = False) -> None:
    """Copy ``label``'s nonzero pixels, its top left at ``at`` in the frame, into ``out`` (top
    left at ``out_at``); ``behind``: only where ``out`` is 0."""
    x0, y0 = at[0] - out_at[0], at[1] - out_at[1]
    h, w = label.shape
    X0, Y0 = max(x0, 0), max(y0, 0)
    X1, Y1 = min(x0 + w, out.shape[1]), min(y0 + h, out.shape[0])
    if X1 <= X0 or Y1 <= Y0:
        return
    src = label[Y0 - y0:Y1 - y0, X0 - x0:X1 - x0]
    dst = out[Y0:Y1, X0:X1]
    np.copyto(dst, src, where=(src > 0) & (dst == 0) if behind else src > 0)
