"""Hand details over the drawn shape: the palm's lines, and skin texture that moves with it.

The heart, head and life lines are placed in the palm's frame; the skin detail is a crop of a
per-episode tile anchored at the wrist.
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.camera import Camera
from handsim.world.hand_dimensions import PALM_LEN
from handsim.world.rig import HandPose

#: Palm creases (heart, head and life lines) in palm lengths (along, across toward the thumb),
#: as :data:`handsim.world.rig.PALM_OUTLINE`.
PALM_LINES = (
    ((0.76, -0.50), (0.80, -0.25), (0.82, -0.02), (0.90, 0.14)),
    ((0.64, 0.36), (0.63, 0.10), (0.58, -0.18), (0.52, -0.40)),
    ((0.65, 0.37), (0.48, 0.24), (0.28, 0.18), (0.08, 0.18)),
)
SKIN_TILE = 1024  # [px] side of the skin-detail tile



def palm_lines(pose: HandPose, camera: Camera, depth_m: float, hand_length_m: float
               ) -> list[np.ndarray]:
    """The palm's heart, head and life lines [px, frame] for ``pose``."""
    axis = np.array([math.cos(pose.palm_angle), math.sin(pose.palm_angle)])
    across = pose.handedness * np.array([-axis[1], axis[0]])  # a left hand's thumb: the other side
    local = np.asarray(PALM_LINES)  # (3, 4, 2): along, toward the thumb
    world = pose.wrist + PALM_LEN * hand_length_m * (local[..., :1] * axis
                                                     - local[..., 1:] * across)
    return list(camera.project(world, depth_m))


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
