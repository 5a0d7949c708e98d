"""The hand drawn part by part, back to front, with the edges where one part lies on another.

Every part (palm, webs, phalanges, thumb) is a polygon from :mod:`~handsim.render.hand_outline`
filled on the colour, alpha, label and part canvases, and on a *detail* canvas: a shading
multiplier (uint8, 128 = 1) that carries what the silhouette's height field cannot, namely the soft
dark rim where a finger lies over the palm or beside another finger, and the creases. A part drawn
later clears the detail beneath it, so a fist's folded fingers hide the palm's lines, and a crease
never shows through the finger that covers it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from handsim.render import hand_outline as shape
from handsim.render.fixed import SHIFT, fix, fix_length
from handsim.render.labels import HAND
from handsim.world.hand_dimensions import FINGER_LENS, FINGER_WIDTHS, INDEX_CORNER, THUMB_WIDTH
from handsim.world.rig import HandPose

#: Shading multipliers (x/128) of a part's rim where it lies on another part, and of a crease:
#: faint, as real ones are at a webcam's resolution (``hand_grain``; docs/tuning.md).
RIM_SHADE, CREASE_SHADE = 108, 116
#: Rim and crease widths as shares of the hand's length [px].
RIM_WIDTH, CREASE_WIDTH = 0.012, 0.01
#: A distal phalanx flexed past this angle [rad] shows its nail to a palm-on camera.
NAIL_FLEXION = 1.7
#: A phalanx flexed toward the camera past this [rad] lies over the palm or another finger and
#: casts a rim on it; straighter ones lie beside each other, edged by the silhouette's shading.
OVER_FLEXION = 0.8
#: A finger whose middle phalanx is flexed past this [rad] is curled: its tip is folded
#: under, with the nail showing at the fold.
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
    """The layer's canvases: premultiplied colour with coverage (RGBA), detail and raised over
    the visible box at ``corigin``, label and parts over the unclipped box at ``origin`` (frame
    coordinates, px). Colours are (r, g, b, 255): one fill draws colour and coverage. ``warp``
    takes (N, 2) pinhole pixels to where the lens shows them (None: a pinhole)."""

    rgba: np.ndarray
    detail: np.ndarray
    raised: np.ndarray  # alpha of the parts lying over others, shaded as their own surface
    label: np.ndarray
    parts: np.ndarray
    corigin: np.ndarray
    origin: np.ndarray
    dorigin: np.ndarray  # where the detail and raised canvases (the hand's box) start
    warp: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        # The canvases' origins are whole pixels: fix(p - o) == fix(p) - fix(o), exactly.
        self._at = [fix(o) for o in (self.corigin, self.origin, self.dorigin)]
        self._raised = False  # nothing raised yet: filling it with 0 would change nothing

    def view(self, points: np.ndarray) -> np.ndarray:
        """Pinhole pixels [frame] where the picture shows them."""
        return points if self.warp is None else self.warp(points)

    def local(self, fixed: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Fixed-point points [frame] on the colour, label and detail canvases."""
        return tuple(fixed - at for at in self._at)

    def fill_local(self, polys: tuple[np.ndarray, np.ndarray, np.ndarray], colour, part: int,
                   convex: bool = True) -> None:
        """One polygon of hand part ``part``, already on the canvases (:meth:`local`), on every
        canvas, clearing the detail beneath it (the label canvas takes the hand from the parts:
        :meth:`finish`)."""
        c, o, d = polys
        fill = cv2.fillConvexPoly if convex else _fill
        fill(self.rgba, c, colour, cv2.LINE_AA, SHIFT)
        fill(self.detail, d, 128, cv2.LINE_AA, SHIFT)
        if self._raised:
            fill(self.raised, d, 0, cv2.LINE_AA, SHIFT)
        fill(self.parts, o, part, cv2.LINE_8, SHIFT)

    def finish(self, box: tuple[int, int, int, int]) -> None:
        """Label the hand where a hand part was drawn (over the arm drawn before it); ``box``
        (x0, y0, x1, y1) on the label canvas holds every hand part."""
        x0, y0, x1, y1 = box
        parts = self.parts[y0:y1, x0:x1]
        np.putmask(self.label[y0:y1, x0:x1], parts > 0, HAND)

    def rim(self, polys: list[np.ndarray], width: int) -> None:
        """The edge the union of ``polys`` (detail-canvas fixed point) makes over what it
        covers: their outlines darken the detail just outside them (inside, the detail is
        cleared again); they are raised."""
        if not polys:
            return
        cv2.polylines(self.detail, polys, True, RIM_SHADE, 2 * width, cv2.LINE_AA, SHIFT)
        for poly in polys:  # one at a time: fillPoly leaves where contours overlap unfilled
            cv2.fillConvexPoly(self.detail, poly, 128, cv2.LINE_AA, SHIFT)
            cv2.fillConvexPoly(self.raised, poly, 255, cv2.LINE_AA, SHIFT)
        self._raised = True

    def crease(self, lines: list[np.ndarray], width: int) -> None:
        """Polylines (detail-canvas fixed point) that darken the detail canvas."""
        cv2.polylines(self.detail, lines, False, CREASE_SHADE, width, cv2.LINE_AA, SHIFT)


def draw_hand(cv: Canvases, pose: HandPose, px: dict, colours: dict, hand_px: float,
              palm_lines: list[np.ndarray], box: tuple[int, int, int, int]) -> None:
    """The palm with its lines, the fingers, their webs, then the thumb, on ``cv``.

    ``px``: the pose's ``palm``, ``fingers`` and ``thumb`` in frame pixels; ``hand_px``: the
    hand's length [px]; ``palm_lines``: the palm's creases [px, frame]; ``box``: where on the
    label canvas the hand lies (:meth:`Canvases.finish`).
    """
    c = colours
    rim = max(1, int(round(RIM_WIDTH * hand_px)))
    thin = max(1, int(round(CREASE_WIDTH * hand_px)))
    widths = np.asarray(FINGER_WIDTHS[:4], float) * hand_px
    thumb_w = THUMB_WIDTH * hand_px
    fingers, thumb = px["fingers"], px["thumb"]
    # All geometry first, fixed in one array per canvas (colour, label, detail), then only
    # drawing calls on slices of it.
    shapes = {
        "phalanges": shape.hand_polygons(fingers, thumb, widths, thumb_w),  # (5, 3, K, 2)
        "creases": _joint_creases(np.concatenate([fingers, thumb[None]]),
                                  np.append(widths, thumb_w)),  # (5, 2, 2, 2)
        "palm": px["palm"],
        "lines": np.asarray(palm_lines),
        "webs": shape.finger_webs(fingers),  # (3, 4, 2)
        "thumb_web": shape.thumb_web(thumb, px["palm"][INDEX_CORNER]),
    }
    flat = cv.local(fix(cv.view(np.concatenate([a.reshape(-1, 2) for a in shapes.values()]))))
    geo, at = {}, 0
    for name, a in shapes.items():
        n = a.size // 2
        geo[name] = tuple(k[at:at + n].reshape(a.shape) for k in flat)
        at += n
    ph, cr = geo["phalanges"], geo["creases"][2]
    flexion = pose.finger_flexion.tolist()
    cv.fill_local(geo["palm"], c["palm"], PALM_PART, convex=False)
    cv.crease(list(geo["lines"][2]), thin)
    for f, order in enumerate(depth_order(pose.finger_flexion, FINGER_LENS).tolist()):
        joints = fingers[f]
        for p in order:
            colour = c["back"] if flexion[f][p] > math.pi / 2 else c["tip"] if p == 2 \
                else c["palm"]
            cv.fill_local(tuple(k[f, p] for k in ph), colour, finger_part(f, p))
            if p == 2 and flexion[f][2] > NAIL_FLEXION:
                _nail(cv.rgba, cv.view(joints[2] + 0.6 * (joints[3] - joints[2])) - cv.corigin,
                      0.3 * widths[f], c["nail"])
        cv.rim([ph[2][f, p] for p in range(3) if flexion[f][p] > OVER_FLEXION], rim)
        cv.crease(list(cr[f]), thin)
        if flexion[f][1] > CURLED:  # the tip folded under: its nail at the fold
            _folded_nail(cv, joints, widths[f], c["nail"], rim)
    for w in range(3):
        cv.fill_local(tuple(k[w] for k in geo["webs"]), c["palm"], PALM_PART, convex=False)
    cv.fill_local(geo["thumb_web"], c["palm"], PALM_PART, convex=False)
    for p in range(3):
        cv.fill_local(tuple(k[4, p] for k in ph), c["tip"] if p == 2 else c["palm"],
                      thumb_part(p))
    cv.rim([ph[2][4, p] for p in (1, 2)], rim)
    cv.crease(list(cr[4]), thin)
    _thumb_nail(cv, thumb, thumb_w, c["nail"])
    cv.finish(box)


def depth_order(flexion: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """A finger's phalanges (accumulated ``flexion`` (3,) [rad] toward the camera, ``lengths``
    (3,); or (F, 3) for F fingers) from the farthest to the nearest the camera, by their
    middles' depth: the order to paint them in. Straight: base to tip; curled 85 deg at the
    MCP: the proximal phalanx, then the tip folded under, then the middle phalanx, whose back
    faces the camera."""
    rise = np.asarray(lengths, float) * np.sin(flexion)
    return np.argsort(np.cumsum(rise, axis=-1) - rise / 2, axis=-1, kind="stable")


def _fill(canvas: np.ndarray, poly: np.ndarray, colour, line_type: int, shift: int) -> None:
    cv2.fillPoly(canvas, [poly], colour, line_type, shift)


def _joint_creases(chains: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Short strokes across each of C chains (C, 4, 2) of widths (C,) [px] at its two middle
    joints (PIP and DIP folds): (C, 2, 2, 2) [px]."""
    d = chains[:, 2:] - chains[:, :2]  # across joint j: from joint j - 1 to joint j + 1
    n = np.stack([-d[..., 1], d[..., 0]], axis=-1) / np.maximum(
        np.hypot(d[..., 0], d[..., 1]), 1e-6)[..., None]
    half = 0.34 * widths[:, None, None] * n
    mid = chains[:, 1:3]
    return np.stack([mid + half, mid - half], axis=2)


def _nail(rgb: np.ndarray, centre: np.ndarray, radius: float, colour) -> None:
    cv2.circle(rgb, tuple(fix(centre)), fix_length(radius), colour, -1, cv2.LINE_AA, SHIFT)


def _folded_nail(cv: Canvases, joints: np.ndarray, width: float, colour, rim: int) -> None:
    """A curled finger's nail: its distal phalanx folds back into the palm, so the nail faces
    the camera just above the middle phalanx's lower end (a fist seen palm-on shows a row of
    them), outlined by the fold's shadow."""
    down = joints[2] - joints[1]
    norm = float(np.hypot(*down))
    if norm < 1e-6:
        return
    u = down / norm
    centre = cv.view(joints[2] - 0.12 * width * u)
    angle = math.degrees(math.atan2(u[1], u[0]))
    # Semi-axes along and across the finger: a nail is 0.6 of its tip wide.
    axes = (fix_length(0.2 * width), fix_length(0.27 * width))
    cv2.ellipse(cv.rgba, tuple(fix(centre - cv.corigin)), axes, angle, 0, 360, colour, -1,
                cv2.LINE_AA, SHIFT)
    cv2.ellipse(cv.detail, tuple(fix(centre - cv.dorigin)), axes, angle, 0, 360, RIM_SHADE,
                max(1, rim), cv2.LINE_AA, SHIFT)


def _thumb_nail(cv: Canvases, thumb: np.ndarray, width: float, colour) -> None:
    """The thumb's nail, seen from the side on its distal phalanx (``thumb`` [px, frame])."""
    thumb = cv.view(thumb) - cv.corigin
    tip_dir = thumb[3] - thumb[2]
    norm = max(float(np.hypot(*tip_dir)), 1e-6)
    side = np.array([tip_dir[1], -tip_dir[0]]) / norm
    centre = thumb[2] + 0.62 * tip_dir + side * 0.22 * width
    axes = (fix_length(0.2 * width), fix_length(0.33 * norm))
    angle = math.degrees(math.atan2(tip_dir[1], tip_dir[0])) - 90
    cv2.ellipse(cv.rgba, tuple(fix(centre)), axes, angle, 0, 360, colour, -1, cv2.LINE_AA, SHIFT)
