"""The hand drawn part by part, back to front, with the edges where one part lies on another.

Every part (palm, webs, phalanges, thumb) is a polygon from :mod:`~.hand_shape` filled on the
colour, alpha, label and part canvases, and on a *detail* canvas: a shading multiplier (uint8,
128 = 1) that carries what the silhouette's height field cannot, namely the soft dark rim where
a finger lies over the palm or beside another finger, and the creases. A part drawn later
clears the detail beneath it, so a fist's folded fingers hide the palm's lines, and a crease
never shows through the finger that covers it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from handsim.render import hand_shape as shape
from handsim.render.fixed import SHIFT, fix
from handsim.render.labels import HAND
from handsim.world.hand_geometry import FINGER_WIDTHS, INDEX_CORNER, THUMB_WIDTH
from handsim.world.rig import HandPose

#: Shading multipliers (x/128) of a part's rim where it lies on another part, and of a crease.
RIM_SHADE, CREASE_SHADE = 100, 108
#: Rim and crease widths as shares of the hand's length [px].
RIM_WIDTH, CREASE_WIDTH = 0.012, 0.01
#: A distal phalanx flexed past this angle [rad] shows its nail to a palm-on camera.
NAIL_FLEXION = 1.7
#: A phalanx flexed toward the camera past this [rad] lies over the palm or another finger and
#: casts a rim on it; straighter ones lie beside each other, edged by the silhouette's shading.
OVER_FLEXION = 0.8
#: A finger whose middle phalanx is flexed past this [rad] is curled: drawn tip first, since
#: its knuckles are nearest the camera.
CURLED = math.pi / 2


#: Ids of the hand's parts in the part canvas, in drawing order (a later part covers an
#: earlier one): the palm, the 3 phalanges of each finger (index to little), the thumb's 3.
PALM_PART = 1


def finger_part(f: int, p: int) -> int:
    return 2 + 3 * f + p


def thumb_part(p: int) -> int:
    return 14 + p


#: The parts each of the 21 keypoints (MediaPipe's order: wrist; thumb CMC, MCP, IP, tip; then
#: index, middle, ring, little: MCP, PIP, DIP, tip) belongs to: it is hidden where another part
#: covers it.
KEYPOINT_PARTS = (
    (PALM_PART,),
    (PALM_PART, thumb_part(0)), (thumb_part(0), thumb_part(1)), (thumb_part(1), thumb_part(2)),
    (thumb_part(2),),
    *((PALM_PART, finger_part(f, 0)) if j == 0 else (finger_part(f, j - 1), finger_part(f, j))
      if j < 3 else (finger_part(f, 2),) for f in range(4) for j in range(4)),
)


@dataclass
class Canvases:
    """The layer's canvases: colour, alpha, detail and raised over the visible box at ``corigin``,
    label and parts over the unclipped box at ``origin`` (frame coordinates, px)."""

    rgb: np.ndarray
    alpha: np.ndarray
    detail: np.ndarray
    raised: np.ndarray  # alpha of the parts lying over others, shaded as their own surface
    label: np.ndarray
    parts: np.ndarray
    corigin: np.ndarray
    origin: np.ndarray
    dorigin: np.ndarray  # where the detail and raised canvases (the hand's box) start

    def __post_init__(self) -> None:
        # The canvases' origins are whole pixels: fix(p - o) == fix(p) - fix(o), exactly.
        self._at = [fix(o) for o in (self.corigin, self.origin, self.dorigin)]

    def fill(self, poly: np.ndarray, colour, part: int, convex: bool = True) -> None:
        """One polygon [px, frame] of hand part ``part`` on every canvas, clearing the detail
        beneath it (the label canvas takes the hand from the parts: :meth:`finish`)."""
        f = fix(poly)
        c, o, d = (f - at for at in self._at)
        fill = cv2.fillConvexPoly if convex else _fill
        fill(self.rgb, c, colour, cv2.LINE_AA, SHIFT)
        fill(self.alpha, c, 255, cv2.LINE_AA, SHIFT)
        fill(self.detail, d, 128, cv2.LINE_AA, SHIFT)
        fill(self.raised, d, 0, cv2.LINE_AA, SHIFT)
        fill(self.parts, o, part, cv2.LINE_8, SHIFT)

    def finish(self) -> None:
        """Label the hand where a hand part was drawn (over the arm drawn before it)."""
        np.putmask(self.label, self.parts > 0, HAND)

    def rim(self, polys: list[np.ndarray], width: int) -> None:
        """The edge the union of ``polys`` makes over what it covers: their outlines darken
        the detail just outside them (inside, the detail is cleared again); they are raised."""
        if not polys:
            return
        c = [fix(p) - self._at[2] for p in polys]
        cv2.polylines(self.detail, c, True, RIM_SHADE, 2 * width, cv2.LINE_AA, SHIFT)
        for poly in c:  # one at a time: fillPoly leaves where contours overlap unfilled
            cv2.fillConvexPoly(self.detail, poly, 128, cv2.LINE_AA, SHIFT)
            cv2.fillConvexPoly(self.raised, poly, 255, cv2.LINE_AA, SHIFT)

    def crease(self, lines: list[np.ndarray], width: int) -> None:
        """Polylines [px, frame] that darken the detail canvas."""
        cv2.polylines(self.detail, [fix(line) - self._at[2] for line in lines], False,
                      CREASE_SHADE, width, cv2.LINE_AA, SHIFT)


def draw_hand(cv: Canvases, pose: HandPose, px: dict, colours: dict, hand_px: float,
              palm_lines: list[np.ndarray]) -> None:
    """The palm with its lines, the fingers, their webs, then the thumb, on ``cv``.

    ``px``: the pose's ``palm``, ``fingers`` and ``thumb`` in frame pixels; ``hand_px``: the
    hand's length [px]; ``palm_lines``: the palm's creases [px, frame].
    """
    c = colours
    rim = max(1, int(round(RIM_WIDTH * hand_px)))
    thin = max(1, int(round(CREASE_WIDTH * hand_px)))
    cv.fill(px["palm"], c["palm"], PALM_PART, convex=False)
    cv.crease(palm_lines, thin)
    back = pose.finger_flexion > math.pi / 2
    for f in range(4):
        joints = px["fingers"][f]
        width = FINGER_WIDTHS[f] * hand_px
        polys = shape.finger_polygons(joints, width)
        order = (2, 1, 0) if pose.finger_flexion[f, 1] > CURLED else (0, 1, 2)
        for p in order:
            colour = c["back"] if back[f, p] else c["tip"] if p == 2 else c["palm"]
            cv.fill(polys[p], colour, finger_part(f, p))
            if p == 2 and pose.finger_flexion[f, 2] > NAIL_FLEXION:
                _nail(cv.rgb, joints[2] + 0.6 * (joints[3] - joints[2]) - cv.corigin,
                      0.3 * width, c["nail"])
        over = [polys[p] for p in range(3) if pose.finger_flexion[f, p] > OVER_FLEXION]
        cv.rim(over, rim)
        cv.crease(list(_joint_creases(joints, width)), thin)
    for web in shape.finger_webs(px["fingers"]):
        cv.fill(web, c["palm"], PALM_PART, convex=False)
    cv.fill(shape.thumb_web(px["thumb"], px["palm"][INDEX_CORNER]), c["palm"], PALM_PART,
            convex=False)
    thumb = shape.thumb_polygons(px["thumb"], THUMB_WIDTH * hand_px)
    for p, poly in enumerate(thumb):
        cv.fill(poly, c["tip"] if p == 2 else c["palm"], thumb_part(p))
    cv.rim(thumb[1:], rim)
    cv.crease(list(_joint_creases(px["thumb"], THUMB_WIDTH * hand_px)), thin)
    _thumb_nail(cv.rgb, px["thumb"] - cv.corigin, THUMB_WIDTH * hand_px, c["nail"])
    cv.finish()


def _fill(canvas: np.ndarray, poly: np.ndarray, colour, line_type: int, shift: int) -> None:
    cv2.fillPoly(canvas, [poly], colour, line_type, shift)


def _joint_creases(joints: np.ndarray, width: float):
    """Short strokes across a finger at its two middle joints (PIP and DIP folds)."""
    for j in (1, 2):
        d = joints[j + 1] - joints[j - 1]
        n = np.array([-d[1], d[0]]) / max(float(np.hypot(*d)), 1e-6)
        yield np.array([joints[j] + 0.34 * width * n, joints[j] - 0.34 * width * n])


def _nail(rgb: np.ndarray, centre: np.ndarray, radius: float, colour) -> None:
    cv2.circle(rgb, tuple(fix(centre)), int(radius * 16), colour, -1, cv2.LINE_AA, SHIFT)


def _thumb_nail(rgb: np.ndarray, thumb: np.ndarray, width: float, colour) -> None:
    """The thumb's nail, seen from the side on its distal phalanx."""
    tip_dir = thumb[3] - thumb[2]
    norm = max(float(np.hypot(*tip_dir)), 1e-6)
    side = np.array([tip_dir[1], -tip_dir[0]]) / norm
    centre = thumb[2] + 0.62 * tip_dir + side * 0.22 * width
    axes = (int(0.2 * width * 16), int(0.33 * norm * 16))
    angle = math.degrees(math.atan2(tip_dir[1], tip_dir[0])) - 90
    cv2.ellipse(rgb, tuple(fix(centre)), axes, angle, 0, 360, colour, -1, cv2.LINE_AA, SHIFT)
