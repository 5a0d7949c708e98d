"""The moving layer: arm and hand drawn each frame, with hard labels for the ground truth.

The arm and hand are drawn into a premultiplied RGBA canvas covering just them (capsule
phalanges and a rounded palm, anti-aliased), shaded as a lit height field, textured with skin
detail that moves with the palm, smeared along the hand's image velocity during the exposure,
and composited into the frame. A hard label canvas drawn with the same primitives is the ground
truth of the moving layer.

The rig is planar, in the hand's plane; the real arm reaches from the body's depth at the
shoulder to the hand's at the wrist. A hand held well before the body (``scene.hand_forward_m``,
or a large ``scene.hand_length_px``) points its forearm toward the lens: the picture shows it
shortened, and narrower at the elbow, farther away, than at the wrist
(:func:`foreshortened_elbow`). Through a distorting lens (``camera.distortion``) every point
drawn goes through it first (:mod:`~handsim.render.lens`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from handsim.render import skin, textures
from handsim.render.blur import BLUR_MIN_PX, composite_clipped, motion_blur
from handsim.render.details import SKIN_TILE, palm_lines, skin_texture
from handsim.render.fixed import SHIFT, fix, fix_length
from handsim.render.hand_parts import Canvases, draw_hand
from handsim.render.labels import ARM_SKIN, CLOTHING
from handsim.render.lens import Lens
from handsim.render.shading import cast_shadow, shade8, shade_inside
from handsim.world.camera import Camera
from handsim.world.hand_dimensions import FINGER_WIDTHS, FOREARM, FOREARM_WIDTHS, UPPER_ARM
from handsim.world.lighting import key_over_room
from handsim.world.rig import HandPose
from handsim.world.scene import Layout, Scene

#: Shading: blur of the height field as a fraction of finger width.
HEIGHT_SIGMA = 0.45
#: A part lying over another (a fist's folded fingers over its palm) is rounded again by its
#: own silhouette, at this share of the hand's shading: in full, as a finger is a whole
#: cylinder wherever it lies (docs/tuning.md).
RAISED_SHADING = 1.0
#: The shading map is computed at 1/SHADING_SCALE resolution (it is smooth).
SHADING_SCALE = 4
#: A sleeve is a little darker than the shirt's front (turned from the light).
SLEEVE_SHADE = 0.92
#: Upper-arm width [m] as seen (a 0.09-0.10 m arm, partly hidden by the torso).
UPPER_ARM_WIDTH_M = 0.075


@dataclass(frozen=True)
class LayerTruth:
    """The moving layer's hard labels in an unclipped box at ``origin`` (x, y) in the frame,
    and the hand's 21 keypoints [px, frame coordinates] with the part canvas that hides them."""

    origin: tuple[int, int]
    label: np.ndarray  # (h, w) uint8: HAND, ARM_SKIN or CLOTHING, 0 elsewhere
    head_offset: tuple[int, int]
    keypoints: np.ndarray  # (21, 2) float64 [px]
    parts: np.ndarray  # (h, w) uint8: the hand part drawn last at each pixel, 0 off the hand
    hand_box: tuple[int, int, int, int] | None = None  # (x0, y0, x1, y1) on label: every HAND
    hidden: int = 0  # hand pixels taken off ``label`` where a layer in front covers them


class ArmLayer:
    """Draws the user's arm and hand for one episode: colours, sleeves and skin detail fixed."""

    def __init__(self, scene: Scene, tone: np.ndarray, rng: np.random.Generator,
                 shirt_rgb: np.ndarray | None = None, lens: Lens | None = None,
                 layout: Layout | None = None, skin_tex: np.ndarray | None = None) -> None:
        """``layout``: where this arm's shoulder is (default the target's,
        ``scene.arm_layout``); ``skin_tex``: the skin detail of the user's other arm, shared."""
        sc = scene.scenario
        self.scene = scene
        self.layout = scene.arm_layout if layout is None else layout
        self.lens = lens  # None: a pinhole
        self.width, self.height = scene.camera.width, scene.camera.height
        self.light = scene.light_direction()
        self.shading = sc.lighting.shading
        self.key = key_over_room(sc.lighting)  # the mixed light's colour over shaded skin
        self.skin_tex = textures.skin_detail(SKIN_TILE, rng, colour=False) if skin_tex is None \
            else skin_tex
        self.colours = {name: tuple(float(v) for v in skin.region(tone, name)) + (255.0,)
                        for name in ("palm", "back", "forearm", "nail", "tip")}
        shirt = sc.person.shirt_rgb if shirt_rgb is None else shirt_rgb
        sleeve = np.asarray(shirt, np.float64) * SLEEVE_SHADE
        self.colours["sleeve"] = (*map(float, sleeve), 255.0)
        self.sleeve = sc.sleeve_fraction  # 0 short, 1 long, between: where it ends
        self.cover: tuple[tuple[int, int], np.ndarray] | None = None

    def draw(self, frame: np.ndarray, pose: HandPose, blur_px, head_offset,
             gains: np.ndarray | None = None) -> LayerTruth:
        """Draw the arm and hand into ``frame`` in place; their labels, unclipped.

        ``gains`` (3,): the layer's own exposure and white balance (over a plate, whose
        pixels keep theirs). Afterwards :attr:`cover` is the (x, y) and alpha of what was
        composited, for effects that apply to the layer only.
        """
        cam, lay = self.scene.camera, self.layout
        d = lay.hand_depth_m
        s = lay.hand_scale
        L = self.scene.scenario.person.hand_length_m
        # Every point drawn, projected at once: shoulder, elbow, wrist, then the hand's.
        hand_m = np.vstack([pose.palm, pose.fingers.reshape(-1, 2), pose.thumb])
        pts = cam.project(np.vstack([lay.shoulder_hand_m, pose.elbow, pose.wrist, hand_m]), d)
        elbow_gain = upper_gain = 1.0  # widths at the elbow and on the upper arm, as at the hand
        if lay.body_depth_m != d:
            pts[1], elbow_gain, upper_gain = foreshortened_elbow(cam, lay, pose, L)
        sh, el, wr = pts[0], pts[1], pts[2]
        hand_pts = pts[3:]
        npalm = len(pose.palm)
        px = {"wrist": wr, "palm": hand_pts[:npalm],
              "fingers": hand_pts[npalm:npalm + 16].reshape(4, 4, 2),
              "thumb": hand_pts[npalm + 16:]}
        lens = self.lens
        grow = 1.0  # the lens's largest magnification here, if above 1
        if lens is not None:  # what is drawn, where the lens shows it
            blur_px = tuple(lens.points(wr + np.array(blur_px) / 2)
                            - lens.points(wr - np.array(blur_px) / 2))
            grow = max(1.0, float(lens.gain(pts).max()))
            pts = lens.points(pts)
        seen_hand = pts[3:]
        margin = int(0.06 * s * grow + abs(blur_px[0]) + abs(blur_px[1])) + 4
        x0, y0 = np.floor(pts.min(0)).astype(int) - margin
        x1, y1 = np.ceil(pts.max(0)).astype(int) + margin
        # The label canvas is unclipped (the hand's off-frame part counts for its visibility);
        # the colour canvas only covers what the frame shows.
        origin = np.array([x0, y0], float)
        label = np.zeros((y1 - y0, x1 - x0), np.uint8)
        parts = np.zeros_like(label)
        cx0, cy0 = max(x0, 0), max(y0, 0)
        cx1, cy1 = max(min(x1, self.width), cx0 + 1), max(min(y1, self.height), cy0 + 1)
        corigin = np.array([cx0, cy0], float)
        rgba = np.zeros((cy1 - cy0, cx1 - cx0, 4), np.uint8)  # premultiplied colour, coverage
        c = self.colours

        def cap(a, b, width, colour, value):
            """A capsule from a to b; a, b: (colour-canvas, label-canvas) fixed-point points."""
            t = max(1, int(round(width)))
            cv2.line(rgba, a[0], b[0], colour, t, cv2.LINE_AA, SHIFT)
            cv2.line(label, a[1], b[1], value, t, cv2.LINE_8, SHIFT)

        def fixed(points):  # both canvases' fixed-point coordinates, as nested int tuples
            seen = points if lens is None else lens.points(points)
            return [tuple(map(tuple, fix(seen - o).reshape(-1, 2).tolist()))
                    for o in (corigin, origin)]

        # Arm: the upper arm from the shoulder, then the forearm, tapered to the wrist.
        if lens is not None:
            upper_gain *= float(lens.gain(((sh + el) / 2)[None])[0])
        arm_w = UPPER_ARM_WIDTH_M * s * upper_gain
        cut = sh + 0.5 * (el - sh)  # a short sleeve ends at mid upper arm
        fc, fl = fixed(np.vstack([sh, el, cut]))
        sh_f, el_f, cut_f = ((fc[i], fl[i]) for i in range(3))
        canvases, origins = (rgba, label), (corigin, origin)
        if self.sleeve < 1:  # bare skin where no sleeve covers it
            cap(cut_f, el_f, arm_w, c["forearm"], ARM_SKIN)
            self._forearm(canvases, el, wr, origins, L * s, c["forearm"], ARM_SKIN,
                          elbow_gain=elbow_gain)
        upper = float(np.hypot(*(el - cut)))
        reach = self.sleeve * (upper + float(np.hypot(*(wr - el))))  # [px] past the cut
        if self.sleeve == 0:
            cap(sh_f, cut_f, arm_w * 1.15, c["sleeve"], CLOTHING)
        elif reach <= upper:  # the sleeve ends on the upper arm
            end = fixed((cut + (el - cut) * reach / max(upper, 1e-6))[None])
            cap(sh_f, (end[0][0], end[1][0]), arm_w * 1.15, c["sleeve"], CLOTHING)
        else:  # over the elbow, down the forearm
            cap(sh_f, el_f, arm_w * 1.15, c["sleeve"], CLOTHING)
            along = (reach - upper) / max(float(np.hypot(*(wr - el))), 1e-6)
            self._forearm(canvases, el, wr, origins, L * s * 1.12, c["sleeve"], CLOTHING,
                          upto=1.0 if self.sleeve == 1 else min(along, 1.0),
                          elbow_gain=elbow_gain)
        # Hand: palm, fingers, webs and thumb, back to front, each edge on the detail canvas,
        # which (with the raised parts' canvas) covers only the hand's box.
        ah, aw = rgba.shape[:2]
        lo, hi = np.floor(seen_hand.min(0)).astype(int) - margin, \
            np.ceil(seen_hand.max(0)).astype(int) + margin
        hx0, hy0 = lo - (cx0, cy0)
        hx1, hy1 = hi - (cx0, cy0)
        hx0, hy0 = min(max(hx0, 0), aw - 1), min(max(hy0, 0), ah - 1)  # off the frame: 1 px
        hx1, hy1 = max(min(hx1, aw), hx0 + 1), max(min(hy1, ah), hy0 + 1)
        detail = np.full((hy1 - hy0, hx1 - hx0), 128, np.uint8)
        raised = np.zeros_like(detail)
        cvs = Canvases(rgba, detail, raised, label, parts, corigin, origin,
                       corigin + (hx0, hy0), None if lens is None else lens.points)
        hand_box = (*map(int, lo - (x0, y0)), *map(int, hi - (x0, y0)))
        draw_hand(cvs, pose, px, c, L * s, palm_lines(pose, cam, d, L), hand_box)
        rgb, alpha = cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB), cv2.extractChannel(rgba, 3)
        sigma = HEIGHT_SIGMA * FINGER_WIDTHS[1] * L * s
        light = shade8(alpha, self.light, sigma, self.shading, scale=SHADING_SCALE)
        hand_light = light[hy0:hy1, hx0:hx1]
        hand_light[:] = cv2.multiply(hand_light, detail, scale=1 / 128)
        if raised.any():
            hand_light[:] = cv2.multiply(hand_light, shade_inside(
                raised, self.light, sigma, RAISED_SHADING * self.shading, scale=SHADING_SCALE),
                scale=1 / 128)
        cv2.multiply(light, skin_texture(self.skin_tex, pts[2] - corigin, alpha.shape), dst=light,
                     scale=1 / 128)
        cv2.multiply(rgb, skin.shading_rgb(light, self.key), dst=rgb, scale=1 / 128)
        cast_shadow(frame, alpha[hy0:hy1, hx0:hx1], (cx0 + hx0, cy0 + hy0), self.light, L * s)
        if gains is not None:  # premultiplied colour: a per-channel gain commutes with alpha
            cv2.transform(rgb, np.diag(gains).astype(np.float32), dst=rgb)
        shift = (0, 0)
        if math.hypot(*blur_px) >= BLUR_MIN_PX:
            rgb, alpha, shift = motion_blur(rgb, alpha, *blur_px)
        composite_clipped(frame, rgb, alpha, (cx0 + shift[0], cy0 + shift[1]))
        self.cover = ((cx0 + shift[0], cy0 + shift[1]), alpha)
        keypoints = np.vstack([wr[None], px["thumb"], px["fingers"].reshape(-1, 2)])
        if lens is not None:
            keypoints = lens.points(keypoints)
        return LayerTruth((int(x0), int(y0)), label, head_offset, keypoints, parts, hand_box)

    def _forearm(self, canvases, elbow, wrist, origins, Ls, colour, value,
                 upto: float = 1.0, elbow_gain: float = 1.0) -> None:
        """A tapered forearm, rounded at both ends, on the (colour, label) canvases.

        ``origins``: the frame positions of the colour (RGBA) canvas and of the label one;
        ``upto`` < 1 ends it that share of the way to the wrist (a sleeve ending there);
        ``elbow_gain`` scales its width at the elbow (farther from the lens than the wrist).
        """
        rgba, label = canvases
        d = wrist - elbow
        n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-6)
        we, ww = FOREARM_WIDTHS[1] * Ls / 2 * elbow_gain, FOREARM_WIDTHS[0] * Ls / 2
        if upto != 1.0:
            wrist, ww = elbow + d * upto, we + (ww - we) * upto
        quad = np.array([elbow + n * we, wrist + n * ww, wrist - n * ww, elbow - n * we])
        ends = ((elbow, we), (wrist, ww))
        if self.lens is not None:
            gains = self.lens.gain(np.array([elbow, wrist]))
            quad = self.lens.points(quad)
            ends = tuple((p, r * g) for p, r, g in zip(self.lens.points(np.array([elbow, wrist])),
                                                        (we, ww), gains, strict=True))
        for canvas, origin, col, aa in ((rgba, origins[0], colour, cv2.LINE_AA),
                                        (label, origins[1], value, cv2.LINE_8)):
            cv2.fillConvexPoly(canvas, fix(quad - origin), col, aa, SHIFT)
            for centre, r in ends:
                cv2.circle(canvas, tuple(fix(centre - origin)), fix_length(r), col, -1, aa, SHIFT)


def foreshortened_elbow(camera: Camera, layout: Layout, pose: HandPose, hand_length_m: float
                        ) -> tuple[np.ndarray, float, float]:
    """Where the picture shows the elbow of an arm reaching from the body's depth to the hand's,
    and the width gains at the elbow and along the upper arm (against the hand's scale).

    The rig's chain (pivot at the armpit, elbow, wrist; in the hand plane [m]) is the arm seen
    with no depth along it. The real arm's depth runs straight from the body's at the pivot to
    the hand's at the wrist, so both segments tilt toward the lens by the same angle and span its
    cosine of their lengths across the picture: the elbow is solved again for those spans between
    the pivot (where its pixel lies at the body's depth) and the wrist, bent to the rig's side,
    and projected at its own depth, as widths are. The shoulder stays on the torso.
    """
    d_hand, d_body = layout.hand_depth_m, layout.body_depth_m
    upper, fore = UPPER_ARM * hand_length_m, FOREARM * hand_length_m
    z_elbow = d_hand + (d_body - d_hand) * fore / (upper + fore)
    tilt = min(abs(d_body - d_hand) / (upper + fore), 1.0)  # the arm's sine toward the lens
    span = math.sqrt(1.0 - tilt * tilt)
    pivot = pose.shoulder * (d_body / d_hand)  # the rig's pivot is at the body's depth
    elbow = _two_link(pivot, pose.wrist, upper * span, fore * span,
                      _side(pose.shoulder, pose.elbow, pose.wrist), upper / (upper + fore))
    return (camera.project(elbow[None], z_elbow)[0], d_hand / z_elbow,
            2 * d_hand / (z_elbow + d_body))


def _side(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """+1 where b lies counter-clockwise of the line a->c (in the hand plane), else -1."""
    d, e = c - a, b - a
    return 1.0 if d[0] * e[1] - d[1] * e[0] >= 0 else -1.0


def _two_link(a: np.ndarray, c: np.ndarray, ab: float, bc: float, side: float,
              share: float) -> np.ndarray:
    """The joint b of links a-b (``ab``) and b-c (``bc``), on ``side`` of a->c; out of reach,
    on the line a-c at ``share`` of the way (the arm straight, pointing past the lens)."""
    d = c - a
    dist = float(np.hypot(*d))
    if dist < 1e-9:
        return a.copy()
    u = d / dist
    if dist >= ab + bc:
        return a + d * share
    along = (ab * ab - bc * bc + dist * dist) / (2 * dist)
    across = math.sqrt(max(ab * ab - along * along, 0.0))
    return a + along * u + side * across * np.array([-u[1], u[0]])
