"""Frames: the static layers composed once, the moving arm and hand drawn every frame.

Layers, back to front: background (office or photo, a second person, a skin-coloured object),
torso, head (a sprite that sways), arm, hand. Per frame the base with the head at its offset is
copied, the arm and hand are drawn into a premultiplied RGBA canvas covering just them (capsule
phalanges and a rounded palm, anti-aliased), shaded as a lit height field, textured with skin
detail that moves with the palm, smeared along the hand's image velocity during the exposure,
composited, then the frame is mapped through the light's colour and gain and gets sensor noise.
A hard label canvas drawn with the same primitives is the ground truth of the moving layers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from handsim import background, person, sensor, skin, textures
from handsim.person import ARM_SKIN, CLOTHING, FACE_SKIN, HAND, OTHER_SKIN
from handsim.rig import FINGER_WIDTHS, FOREARM_WIDTHS, PALM_LEN, PALM_WIDTH, THUMB_WIDTH, HandPose
from handsim.scenario import Person
from handsim.scene import Scene
from handsim.shading import shade8

SHIFT = person.SHIFT
SKIN_TILE = 1024  # [px] side of the skin-detail tile
#: Palm creases (heart, head, life lines) in palm-local fractions (along, toward the thumb).
PALM_LINES = (
    ((0.78, -0.48), (0.8, -0.2), (0.76, 0.1), (0.82, 0.3)),
    ((0.6, 0.42), (0.64, 0.1), (0.6, -0.2), (0.55, -0.4)),
    ((0.62, 0.44), (0.45, 0.3), (0.25, 0.22), (0.08, 0.2)),
)
#: Shading: blur of the height field as a fraction of finger width, and light contrast.
HEIGHT_SIGMA = 0.45
#: A distal phalanx flexed past this angle [rad] shows its nail to a palm-on camera.
NAIL_FLEXION = 1.7
#: The shading map is computed at 1/SHADING_SCALE resolution (it is smooth).
SHADING_SCALE = 4
#: Halving passes of the motion blur (2**passes taps along the smear); smears up to
#: BLUR_SHORT_PX get two passes; from BLUR_HALF_RES_PX on they are computed at half resolution.
BLUR_PASSES, BLUR_SHORT_PX, BLUR_HALF_RES_PX = 3, 4.0, 8.0
#: Smears shorter than this [px] are within the lens's own softness and are not drawn.
BLUR_MIN_PX = 1.5
#: Motion within atan(0.25) = 14 deg of an image axis is smeared along that axis alone.
AXIS_TOLERANCE = 0.25
#: A second person in the background stands this far from the camera [m].
SECOND_PERSON_DEPTH_M = 2.4
#: The skin-coloured object: colours (sRGB) and size [m] at the user's depth.
OBJECTS = {"wood": (196, 146, 98), "cardboard": (190, 150, 105)}
OBJECT_SIZE_M = (0.16, 0.2)
#: Upper-arm width [m] as seen (a 0.09-0.10 m arm, partly hidden by the torso).
UPPER_ARM_WIDTH_M = 0.075


@dataclass(frozen=True)
class LayerTruth:
    """The moving layer's hard labels in an unclipped box at ``origin`` (x, y) in the frame."""

    origin: tuple[int, int]
    label: np.ndarray  # (h, w) uint8: HAND, ARM_SKIN or CLOTHING, 0 elsewhere
    head_offset: tuple[int, int]


class Renderer:
    """Draws the frames of one episode of a :class:`~handsim.scene.Scene`."""

    def __init__(self, scene: Scene, rng: np.random.Generator) -> None:
        sc = scene.scenario
        self.scene = scene
        self.height, self.width = scene.camera.height, scene.camera.width
        self.tone = skin.draw_tone(sc.person.skin_rgb, rng)
        light = scene.light_direction()
        self.light = light
        self.shading = sc.lighting.shading
        self.base, self.base_label = self._static_layers(rng)
        self.head = person.draw_head(sc.person, self.tone, scene.layout.body_scale, light, rng)
        self.head_at = tuple(int(round(v)) for v in scene.layout.face_px)
        self._head_cache: dict[tuple[int, int], tuple] = {}
        self.skin_tex = textures.skin_detail(SKIN_TILE, rng, colour=False)
        self.noise = sensor.NoiseTile(sc.camera.noise_sigma / math.sqrt(max(sc.lighting.gain,
                                                                              0.1)),
                                      self.height, self.width, rng)
        self.colours = {name: tuple(float(v) for v in skin.region(self.tone, name)) + (255.0,)
                        for name in ("palm", "back", "forearm", "crease", "nail")}
        sleeve = np.asarray(sc.person.shirt_rgb, np.float64) * 0.92
        self.colours["sleeve"] = (*map(float, sleeve), 255.0)
        self.sleeves = sc.sleeves

    # -- static layers ----------------------------------------------------------------------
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
        person.draw_torso(rgb, label, sc.person, self.tone, lay.face_px, lay.body_scale,
                          sc.sleeves, self.scene.light_direction(), rng)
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

    def _head_roi(self, offset: tuple[int, int]):
        """Base with the head at ``offset``, for the head's box: (slice, rgb, label), cached."""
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

    # -- per frame --------------------------------------------------------------------------
    def render(self, rng: np.random.Generator, blur_px: tuple[float, float]
               ) -> tuple[np.ndarray, LayerTruth]:
        """The current frame of the scene (RGB uint8) and its moving layer's labels."""
        sc = self.scene
        offset = sc.head_offset_px()
        sl, head_rgb, _ = self._head_roi(offset)
        frame = self.base.copy()
        frame[sl] = head_rgb
        truth = self._draw_arm(frame, sc.pose, blur_px, offset)
        m = np.diag(sc.lighting.gains(min(sc.frame, sc.last_frame))).astype(np.float32)
        cv2.transform(frame, m, dst=frame)
        self.noise.apply(frame, rng)
        q = sc.scenario.camera.jpeg_quality
        return (sensor.jpeg(frame, q) if q else frame), truth

    def background_crop(self, head_offset: tuple[int, int], x0: int, y0: int, x1: int,
                        y1: int) -> np.ndarray:
        """Labels of the static layers in the box [x0, x1) x [y0, y1), head at its offset."""
        sl, _, head_label = self._head_roi(head_offset)
        out = self.base_label[y0:y1, x0:x1].copy()
        hy0, hx0 = sl[0].start, sl[1].start
        ix0, iy0 = max(x0, hx0), max(y0, hy0)
        ix1, iy1 = min(x1, hx0 + head_label.shape[1]), min(y1, hy0 + head_label.shape[0])
        if ix1 > ix0 and iy1 > iy0:
            out[iy0 - y0:iy1 - y0, ix0 - x0:ix1 - x0] = head_label[iy0 - hy0:iy1 - hy0,
                                                                   ix0 - hx0:ix1 - hx0]
        return out

    def label_image(self, truth: LayerTruth) -> np.ndarray:
        """(H, W) uint8 labels of the whole frame (see :mod:`handsim.truth`)."""
        label = self.background_crop(truth.head_offset, 0, 0, self.width, self.height)
        ox, oy = truth.origin
        h, w = truth.label.shape
        X0, Y0 = max(ox, 0), max(oy, 0)
        X1, Y1 = min(ox + w, self.width), min(oy + h, self.height)
        if X1 > X0 and Y1 > Y0:
            src = truth.label[Y0 - oy:Y1 - oy, X0 - ox:X1 - ox]
            np.copyto(label[Y0:Y1, X0:X1], src, where=src > 0)
        return label

    def _draw_arm(self, frame: np.ndarray, pose: HandPose, blur_px, head_offset) -> LayerTruth:
        cam, lay = self.scene.camera, self.scene.layout
        d = lay.hand_depth_m
        s = lay.hand_scale
        L = self.scene.scenario.person.hand_length_m
        px = {k: cam.project(getattr(pose, k), d) for k in
              ("elbow", "wrist", "palm", "fingers", "thumb")}
        px["shoulder"] = cam.project(lay.shoulder_hand_m, d)
        margin = int(0.06 * s + abs(blur_px[0]) + abs(blur_px[1])) + 4
        allpts = np.vstack([px["shoulder"][None], px["elbow"][None], px["palm"],
                            px["fingers"].reshape(-1, 2), px["thumb"]])
        x0, y0 = np.floor(allpts.min(0)).astype(int) - margin
        x1, y1 = np.ceil(allpts.max(0)).astype(int) + margin
        # The label canvas is unclipped (the hand's off-frame part counts for its visibility);
        # the colour canvas only covers what the frame shows.
        origin = np.array([x0, y0], float)
        label = np.zeros((y1 - y0, x1 - x0), np.uint8)
        cx0, cy0 = max(x0, 0), max(y0, 0)
        cx1, cy1 = max(min(x1, self.width), cx0 + 1), max(min(y1, self.height), cy0 + 1)
        corigin = np.array([cx0, cy0], float)
        rgb = np.zeros((cy1 - cy0, cx1 - cx0, 3), np.uint8)
        alpha = np.zeros((cy1 - cy0, cx1 - cx0), np.uint8)
        c = self.colours

        def cap(a, b, width, colour, value):
            """A capsule from a to b; a, b: (colour-canvas, label-canvas) fixed-point points."""
            t = max(1, int(round(width)))
            cv2.line(rgb, a[0], b[0], colour, t, cv2.LINE_AA, SHIFT)
            cv2.line(alpha, a[0], b[0], 255, t, cv2.LINE_AA, SHIFT)
            cv2.line(label, a[1], b[1], value, t, cv2.LINE_8, SHIFT)

        def fixed(points):  # both canvases' fixed-point coordinates, as nested int tuples
            return [tuple(map(tuple, _fix(points - o).reshape(-1, 2).tolist()))
                    for o in (corigin, origin)]

        # Arm: the upper arm from the shoulder, then the forearm, tapered to the wrist.
        arm_w = UPPER_ARM_WIDTH_M * s
        sh, el, wr = px["shoulder"], px["elbow"], px["wrist"]
        fc, fl = fixed(np.vstack([sh, el, sh + 0.5 * (el - sh)]))
        sh_f, el_f, cut_f = ((fc[i], fl[i]) for i in range(3))
        if self.sleeves == "short":
            cap(cut_f, el_f, arm_w, c["forearm"], ARM_SKIN)
            self._forearm((rgb, alpha, label), el, wr, (corigin, origin), L * s, c["forearm"],
                          ARM_SKIN)
            cap(sh_f, cut_f, arm_w * 1.15, c["sleeve"], CLOTHING)
        else:
            cap(sh_f, el_f, arm_w * 1.15, c["sleeve"], CLOTHING)
            self._forearm((rgb, alpha, label), el, wr, (corigin, origin), L * s * 1.12,
                          c["sleeve"], CLOTHING)
        # Hand: palm, fingers, thumb (in front of the palm when it crosses it).
        palm = _fix(px["palm"] - corigin)
        cv2.fillPoly(rgb, [palm], c["palm"], cv2.LINE_AA, SHIFT)
        cv2.fillPoly(alpha, [palm], 255, cv2.LINE_AA, SHIFT)
        cv2.fillPoly(label, [_fix(px["palm"] - origin)], HAND, cv2.LINE_8, SHIFT)
        fc, fl = fixed(px["fingers"])
        back = pose.finger_flexion > math.pi / 2
        for f in range(4):
            for p in range(3):
                i = 4 * f + p
                width = FINGER_WIDTHS[f] * L * s * (1 - 0.08 * p)
                cap((fc[i], fl[i]), (fc[i + 1], fl[i + 1]), width,
                    c["back"] if back[f, p] else c["palm"], HAND)
        tc, tl = fixed(px["thumb"])
        for p in range(3):
            cap((tc[p], tl[p]), (tc[p + 1], tl[p + 1]), THUMB_WIDTH * L * s * (1 - 0.08 * p),
                c["palm"], HAND)
        self._details(rgb, pose, px, corigin, L * s)
        light = shade8(alpha, self.light, HEIGHT_SIGMA * FINGER_WIDTHS[1] * L * s, self.shading,
                       scale=SHADING_SCALE)
        cv2.multiply(light, self._texture(pose, corigin, alpha.shape), dst=light, scale=1 / 128)
        cv2.multiply(rgb, cv2.cvtColor(light, cv2.COLOR_GRAY2RGB), dst=rgb, scale=1 / 128)
        shift = (0, 0)
        if math.hypot(*blur_px) >= BLUR_MIN_PX:
            rgb, alpha, shift = _motion_blur(rgb, alpha, *blur_px)
        _composite_clipped(frame, rgb, alpha, (cx0 + shift[0], cy0 + shift[1]))
        return LayerTruth((int(x0), int(y0)), label, head_offset)

    def _forearm(self, canvases, elbow, wrist, origins, Ls, colour, value) -> None:
        """A tapered forearm, rounded at both ends, on the (colour, alpha, label) canvases.

        ``origins``: the frame positions of the colour (and alpha) canvas and of the label one.
        """
        rgb, alpha, label = canvases
        d = wrist - elbow
        n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-6)
        we, ww = FOREARM_WIDTHS[1] * Ls / 2, FOREARM_WIDTHS[0] * Ls / 2
        quad = np.array([elbow + n * we, wrist + n * ww, wrist - n * ww, elbow - n * we])
        for canvas, origin, col, aa in ((rgb, origins[0], colour, cv2.LINE_AA),
                                        (alpha, origins[0], 255, cv2.LINE_AA),
                                        (label, origins[1], value, cv2.LINE_8)):
            cv2.fillConvexPoly(canvas, _fix(quad - origin), col, aa, SHIFT)
            for centre, r in ((elbow, we), (wrist, ww)):
                cv2.circle(canvas, tuple(_fix(centre - origin)), int(r * 16), col, -1, aa, SHIFT)

    def _details(self, rgb, pose: HandPose, px, origin, Ls) -> None:
        """Creases at the finger joints and on the palm, and nails where they face the camera."""
        crease, nail = self.colours["crease"], self.colours["nail"]
        L = self.scene.scenario.person.hand_length_m
        axis = np.array([math.cos(pose.palm_angle), math.sin(pose.palm_angle)])
        across = np.array([-axis[1], axis[0]])
        local = np.asarray(PALM_LINES)  # (3, 4, 2): along, toward the thumb
        world = (pose.wrist + local[..., :1] * PALM_LEN * L * axis
                 - local[..., 1:] * PALM_WIDTH * L * across)
        lines = list(_fix(self.scene.camera.project(world, self.scene.layout.hand_depth_m)
                          - origin))
        # PIP and DIP creases: short strokes across each finger at its middle two joints.
        f = px["fingers"]  # (4, 4, 2)
        seg = f[:, 2:4] - f[:, 0:2]
        normal = np.stack([-seg[..., 1], seg[..., 0]], -1)
        normal /= np.maximum(np.hypot(normal[..., 0], normal[..., 1]), 1e-6)[..., None]
        half = (0.32 * FINGER_WIDTHS * Ls)[:, None, None]
        joints = f[:, 1:3]
        strokes = np.stack([joints + normal * half, joints - normal * half], 2).reshape(-1, 2, 2)
        lines += list(_fix(strokes - origin))
        cv2.polylines(rgb, lines, False, crease, max(1, int(round(0.012 * Ls))), cv2.LINE_AA,
                      SHIFT)
        for i in np.flatnonzero(pose.finger_flexion[:, 2] > NAIL_FLEXION):
            centre = f[i, 2] + 0.6 * (f[i, 3] - f[i, 2])
            cv2.circle(rgb, tuple(_fix(centre - origin)), int(0.3 * FINGER_WIDTHS[i] * Ls * 16),
                       nail, -1, cv2.LINE_AA, SHIFT)
        th = px["thumb"]
        tip_dir = th[3] - th[2]
        norm = max(float(np.hypot(*tip_dir)), 1e-6)
        side = np.array([tip_dir[1], -tip_dir[0]]) / norm
        centre = th[2] + 0.62 * tip_dir + side * 0.22 * THUMB_WIDTH * Ls
        axes = (int(0.2 * THUMB_WIDTH * Ls * 16), int(0.33 * norm * 16))
        angle = math.degrees(math.atan2(tip_dir[1], tip_dir[0])) - 90
        cv2.ellipse(rgb, tuple(_fix(centre - origin)), axes, angle, 0, 360, nail, -1,
                    cv2.LINE_AA, SHIFT)

    def _texture(self, pose: HandPose, origin, shape: tuple[int, int]) -> np.ndarray:
        """Skin detail that moves with the hand: a crop of the tile anchored at the wrist.

        Translation only, at whole pixels: warping the tile by the palm's rotation costs more
        than the rest of the hand, and the detail is fine noise whose rotation is invisible.
        """
        wrist = self.scene.camera.project(pose.wrist, self.scene.layout.hand_depth_m) - origin
        h, w = shape
        tile = self.skin_tex
        x0 = int(np.clip(round(SKIN_TILE / 2 - wrist[0]), 0, max(tile.shape[1] - w, 0)))
        y0 = int(np.clip(round(SKIN_TILE / 2 - wrist[1]), 0, max(tile.shape[0] - h, 0)))
        crop = tile[y0:y0 + h, x0:x0 + w]
        if crop.shape[:2] != (h, w):  # a layer larger than the tile: repeat the tile
            crop = np.pad(crop, ((0, h - crop.shape[0]), (0, w - crop.shape[1])), mode="wrap")
        return crop


def _fix(points: np.ndarray) -> np.ndarray:
    """Float pixel coordinates to cv2's fixed point with ``SHIFT`` fractional bits."""
    return np.round(np.asarray(points) * (1 << SHIFT)).astype(np.int32)


def _motion_blur(rgb: np.ndarray, alpha: np.ndarray, dx: float, dy: float
                 ) -> tuple[np.ndarray, np.ndarray, tuple[int, int]]:
    """Smear premultiplied colour and alpha along (dx, dy) [px], the motion during the exposure.

    Returns the smeared layers and the whole-pixel offset at which to composite them so that the
    smear is centred on the hand's position at the frame time (where the ground truth is). Near
    axis-aligned motion is a 1-D box filter (``cv2.blur``); other directions use repeated
    halving: each pass averages the layer with a copy shifted by half the previous shift, so n
    passes give 2**n evenly spaced taps. Long smears run at half resolution: the smear erases
    the detail that halving loses.
    """
    length = math.hypot(dx, dy)
    k = int(round(length)) + 1
    if abs(dy) <= AXIS_TOLERANCE * abs(dx):
        return cv2.blur(rgb, (k, 1)), cv2.blur(alpha, (k, 1)), (0, 0)
    if abs(dx) <= AXIS_TOLERANCE * abs(dy):
        return cv2.blur(rgb, (1, k)), cv2.blur(alpha, (1, k)), (0, 0)
    rgba = cv2.merge([rgb, alpha])
    h, w = alpha.shape
    half = length >= BLUR_HALF_RES_PX
    scale = 2 if half else 1
    if half:
        rgba = cv2.resize(rgba, (w // 2, h // 2), interpolation=cv2.INTER_AREA)
    size = (rgba.shape[1], rgba.shape[0])
    passes = BLUR_PASSES if length > BLUR_SHORT_PX else 2
    sx, sy = -dx / 2 / scale, -dy / 2 / scale
    for _ in range(passes):
        shifted = cv2.warpAffine(rgba, np.float32([[1, 0, sx], [0, 1, sy]]), size,
                                 flags=cv2.INTER_LINEAR)
        rgba = cv2.addWeighted(rgba, 0.5, shifted, 0.5, 0.0)
        sx, sy = sx / 2, sy / 2
    if half:
        rgba = cv2.resize(rgba, (w, h), interpolation=cv2.INTER_LINEAR)
    # The taps span [-(1 - 2**-passes) d, 0]; move their middle back onto the frame time.
    centre = (1 - 2.0**-passes) / 2
    offset = (int(round(dx * centre)), int(round(dy * centre)))
    return cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB), cv2.extractChannel(rgba, 3), offset


def _composite_clipped(frame: np.ndarray, rgb: np.ndarray, alpha: np.ndarray,
                       at: tuple[int, int]) -> None:
    x0, y0 = at
    h, w = alpha.shape
    X0, Y0 = max(x0, 0), max(y0, 0)
    X1, Y1 = min(x0 + w, frame.shape[1]), min(y0 + h, frame.shape[0])
    if X1 > X0 and Y1 > Y0:
        src = np.s_[Y0 - y0:Y1 - y0, X0 - x0:X1 - x0]
        person.composite(frame[Y0:Y1, X0:X1], rgb[src], alpha[src])


__all__ = ["Renderer", "LayerTruth", "HAND", "ARM_SKIN", "FACE_SKIN", "OTHER_SKIN", "CLOTHING"]
