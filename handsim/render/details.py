"""Hand details over the drawn shape: creases, nails, and skin texture that moves with it.

Creases sit at the finger joints and on the palm (heart, head and life lines); nails show where
a distal phalanx is flexed toward the camera; the skin detail is a crop of a per-episode tile
anchored at the wrist.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from handsim.render.fixed import SHIFT, fix
from handsim.world.camera import Camera
from handsim.world.hand_geometry import FINGER_WIDTHS, PALM_LEN, THUMB_WIDTH
from handsim.world.rig import HandPose

#: Palm creases (heart, head and life lines) in palm lengths (along, across toward the thumb),
#: as :data:`handsim.world.rig.PALM_OUTLINE`.
PALM_LINES = (
    ((0.76, -0.50), (0.80, -0.25), (0.82, -0.02), (0.90, 0.14)),
    ((0.64, 0.36), (0.63, 0.10), (0.58, -0.18), (0.52, -0.40)),
    ((0.65, 0.37), (0.48, 0.24), (0.28, 0.18), (0.08, 0.18)),
)
#: A distal phalanx flexed past this angle [rad] shows its nail to a palm-on camera.
NAIL_FLEXION = 1.7
SKIN_TILE = 1024  # [px] side of the skin-detail tile


def draw_details(rgb: np.ndarray, pose: HandPose, px: dict, origin: np.ndarray, Ls: float,
                 colours: dict, camera: Camera, depth_m: float, hand_length_m: float) -> None:
    """Creases at the finger joints and on the palm, and nails where they face the camera."""
    crease, nail = colours["crease"], colours["nail"]
    L = hand_length_m
    axis = np.array([math.cos(pose.palm_angle), math.sin(pose.palm_angle)])
    across = np.array([-axis[1], axis[0]])
    local = np.asarray(PALM_LINES)  # (3, 4, 2): along, toward the thumb
    world = pose.wrist + PALM_LEN * L * (local[..., :1] * axis - local[..., 1:] * across)
    lines = list(fix(camera.project(world, depth_m) - origin))
    # PIP and DIP creases: short strokes across each finger at its middle two joints.
    f = px["fingers"]  # (4, 4, 2)
    seg = f[:, 2:4] - f[:, 0:2]
    normal = np.stack([-seg[..., 1], seg[..., 0]], -1)
    normal /= np.maximum(np.hypot(normal[..., 0], normal[..., 1]), 1e-6)[..., None]
    half = (0.32 * FINGER_WIDTHS * Ls)[:, None, None]
    joints = f[:, 1:3]
    strokes = np.stack([joints + normal * half, joints - normal * half], 2).reshape(-1, 2, 2)
    lines += list(fix(strokes - origin))
    cv2.polylines(rgb, lines, False, crease, max(1, int(round(0.012 * Ls))), cv2.LINE_AA,
                  SHIFT)
    for i in np.flatnonzero(pose.finger_flexion[:, 2] > NAIL_FLEXION):
        centre = f[i, 2] + 0.6 * (f[i, 3] - f[i, 2])
        cv2.circle(rgb, tuple(fix(centre - origin)), int(0.3 * FINGER_WIDTHS[i] * Ls * 16),
                   nail, -1, cv2.LINE_AA, SHIFT)
    th = px["thumb"]
    tip_dir = th[3] - th[2]
    norm = max(float(np.hypot(*tip_dir)), 1e-6)
    side = np.array([tip_dir[1], -tip_dir[0]]) / norm
    centre = th[2] + 0.62 * tip_dir + side * 0.22 * THUMB_WIDTH * Ls
    axes = (int(0.2 * THUMB_WIDTH * Ls * 16), int(0.33 * norm * 16))
    angle = math.degrees(math.atan2(tip_dir[1], tip_dir[0])) - 90
    cv2.ellipse(rgb, tuple(fix(centre - origin)), axes, angle, 0, 360, nail, -1,
                cv2.LINE_AA, SHIFT)


def skin_texture(tile: np.ndarray, wrist: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Skin detail that moves with the hand: a crop of ``tile`` anchored at ``wrist``
    (the wrist in the layer's own pixels).

    Translation only, at whole pixels: warping the tile by the palm's rotation costs more
    than the rest of the hand, and the detail is fine noise whose rotation is invisible.
    """
    h, w = shape
    x0 = int(np.clip(round(SKIN_TILE / 2 - wrist[0]), 0, max(tile.shape[1] - w, 0)))
    y0 = int(np.clip(round(SKIN_TILE / 2 - wrist[1]), 0, max(tile.shape[0] - h, 0)))
    crop = tile[y0:y0 + h, x0:x0 + w]
    if crop.shape[:2] != (h, w):  # a layer larger than the tile: repeat the tile
        crop = np.pad(crop, ((0, h - crop.shape[0]), (0, w - crop.shape[1])), mode="wrap")
    return crop
