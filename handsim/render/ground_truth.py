"""Ground truth from the scene state: the hand mask and what follows from it.

Two criteria say whether a point is "on the hand": ``mask`` (on a hand pixel) and ``hull``
(inside the convex hull of the visible hand: between two fingers counts, as a person judging
by eye counts it).

The hand is palm, fingers and thumb, ending at the wrist crease (the paper: wrist and arm skin
are not hand). Its mask is the moving layer's hard label canvas, drawn with the same primitives
as the frame, so it is exactly where the hand was drawn, never guessed from pixels.

The hand's 21 keypoints (MediaPipe's order: 0 wrist, 1-4 thumb CMC/MCP/IP/tip, 5-8 index
MCP/PIP/DIP/tip, 9-12 middle, 13-16 ring, 17-20 little) are the rig's joints projected as the
hand was drawn; a keypoint is visible when it is inside the frame and no other part of the hand
was drawn over it (:func:`keypoint_visibility`).

Label image values: 0 background, 1 hand, 2 arm skin, 3 face and neck skin, 4 other skin (a
second person), 5 clothing, hair and objects.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from handsim.render.arm import LayerTruth
from handsim.render.hand_parts import KEYPOINT_PARTS
from handsim.render.labels import FACE_SKIN, HAND

#: The two ways a point can be "on the hand" (see the module docstring).
CRITERIA = ("mask", "hull")
#: The hand counts as over the face when at least this fraction of its visible pixels cover
#: face or neck skin.
OVER_FACE_FRACTION = 0.10


@dataclass(frozen=True)
class HandTruth:
    """Per-frame ground truth of the hand, in frame pixels."""

    centroid: tuple[float, float]  # (x, y); (nan, nan) when no hand pixel is visible
    bbox: tuple[int, int, int, int]  # (x, y, w, h); zeros when not visible
    visible_fraction: float  # visible hand pixels / all hand pixels, in and out of frame
    over_face: bool
    mask_origin: tuple[int, int]  # the mask crop's top-left in the frame
    mask: np.ndarray  # (h, w) bool crop of the visible hand


def hand_truth(layer: LayerTruth, behind: Callable[[int, int, int, int], np.ndarray],
               frame_shape: tuple[int, int]) -> HandTruth:
    """Hand truth from the moving layer; ``behind(x0, y0, x1, y1)`` gives the labels under it."""
    H, W = frame_shape
    ox, oy = layer.origin
    label = layer.label
    if layer.hand_box is not None:  # the hand lies in this box: the rest need not be read
        bx0, by0, bx1, by1 = layer.hand_box  # inside the label canvas, by construction
        label = label[by0:by1, bx0:bx1]
        ox, oy = ox + bx0, oy + by0
    if label.size <= 4:  # OpenCV would take so small an array for a scalar: no hand drawn
        hand8 = np.where(label == HAND, np.uint8(255), np.uint8(0))
    else:
        hand8 = cv2.compare(label, HAND, cv2.CMP_EQ)  # 255 on the hand, as uint8 for cv2
    total = cv2.countNonZero(hand8) + layer.hidden  # with what the other hand hides
    h, w = hand8.shape
    X0, Y0, X1, Y1 = max(ox, 0), max(oy, 0), min(ox + w, W), min(oy + h, H)
    crop8 = (hand8[Y0 - oy:Y1 - oy, X0 - ox:X1 - ox] if X1 > X0 and Y1 > Y0
             else np.zeros((0, 0), np.uint8))
    visible = cv2.countNonZero(crop8) if crop8.size else 0
    if visible == 0:
        return HandTruth((float("nan"),) * 2, (0, 0, 0, 0), 0.0, False, (X0, Y0),
                         np.zeros((0, 0), bool))
    cx, cy = centroid(crop8)
    cx, cy = cx + X0, cy + Y0
    bx, by, bw, bh = cv2.boundingRect(crop8)
    crop = crop8 > 0
    face = behind(X0, Y0, X1, Y1) == FACE_SKIN
    over = np.count_nonzero(face & crop) >= OVER_FACE_FRACTION * visible
    return HandTruth((float(cx), float(cy)), (bx + X0, by + Y0, bw, bh), visible / total,
                     bool(over), (X0, Y0), crop)


def centroid(mask8: np.ndarray) -> tuple[float, float]:
    """Centroid (x, y) [px] of a 0/255 uint8 mask with at least one pixel set.

    From its column and row sums (whole numbers, exact in a double), as the binary image
    moments m10 / m00 and m01 / m00 would give it, in a third of ``cv2.moments``' time.
    """
    cols = cv2.reduce(mask8, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S).ravel().astype(np.float64)
    rows = cv2.reduce(mask8, 1, cv2.REDUCE_SUM, dtype=cv2.CV_32S).ravel().astype(np.float64)
    total = cols.sum()
    return float(cols @ np.arange(len(cols)) / total), float(rows @ np.arange(len(rows)) / total)


def on_hand(truth: HandTruth, point: np.ndarray) -> bool:
    """Whether ``point`` (x, y) [px] falls on a hand pixel (pixel containing the point)."""
    x, y = int(np.floor(point[0])) - truth.mask_origin[0], int(np.floor(point[1])) - \
        truth.mask_origin[1]
    h, w = truth.mask.shape
    return bool(0 <= x < w and 0 <= y < h and truth.mask[y, x])


def full_mask(truth: HandTruth, frame_shape: tuple[int, int]) -> np.ndarray:
    """(H, W) bool hand mask of the whole frame."""
    out = np.zeros(frame_shape, bool)
    h, w = truth.mask.shape
    x0, y0 = truth.mask_origin
    out[y0:y0 + h, x0:x0 + w] = truth.mask
    return out


def hand_hull(truth: HandTruth) -> np.ndarray | None:
    """(K, 1, 2) int32 convex hull of the visible hand in frame pixels, or None if unseen."""
    if truth.mask.size == 0 or not truth.mask.any():
        return None
    return mask_hull(truth.mask.astype(np.uint8)) + np.array(truth.mask_origin, np.int32)


def mask_hull(mask8: np.ndarray) -> np.ndarray:
    """(K, 1, 2) int32 convex hull of the nonzero pixels of a uint8 mask (at least one).

    The hull of a pixel set is the hull of its outer boundary pixels, so it is taken over the
    external contours (a few hundred points) rather than every pixel (tens of thousands).
    """
    contours, _ = cv2.findContours(mask8, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    return cv2.convexHull(np.concatenate(contours))


def in_hull(hull: np.ndarray | None, point: np.ndarray) -> bool:
    """Whether ``point`` (x, y) [px] lies inside or on the hull (pixel centres as the mask's)."""
    if hull is None or not np.all(np.isfinite(point)):
        return False
    x, y = np.floor(np.asarray(point, float))
    return cv2.pointPolygonTest(hull, (float(x), float(y)), False) >= 0


def keypoint_visibility(layer: LayerTruth, frame_shape: tuple[int, int]) -> np.ndarray:
    """(21,) bool: each keypoint lies inside the frame and on one of its own parts, not under
    another part of the hand drawn over it (the thumb across a fist, a finger over the palm).

    A keypoint on the very edge of its part (no hand part at its pixel, as a joint's centre on a
    polygon edge can fall) counts as visible when one of the 8 pixels around it is its own.
    """
    H, W = frame_shape
    h, w = layer.parts.shape
    xy = np.floor(layer.keypoints).astype(np.int64)
    local = xy - np.array(layer.origin)
    ok = ((xy >= 0) & (xy < (W, H))).all(1) & ((local >= 0) & (local < (w, h))).all(1)
    here = np.zeros(len(xy), np.uint8)
    here[ok] = layer.parts[local[ok, 1], local[ok, 0]]
    out = ok & (OWNERS == here[:, None]).any(1)
    edge = np.flatnonzero(ok & (here == 0))  # on the edge of its part: look around it
    if len(edge):
        # (E, 9) pixels around each; clamped at the canvas's edge, where they repeat its pixels
        ys = np.clip(local[edge, 1, None] + AROUND[:, 1], 0, h - 1)
        xs = np.clip(local[edge, 0, None] + AROUND[:, 0], 0, w - 1)
        near = layer.parts[ys, xs]
        out[edge] = (near[:, :, None] == OWNERS[edge, None, :]).any((1, 2))
    return out


#: The 3x3 neighbourhood of a pixel, (9, 2) offsets (dx, dy).
AROUND = np.array([(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
#: KEYPOINT_PARTS as a (21, 2) array, padded with a part id no pixel has.
OWNERS = np.array([(*parts, 255)[:2] for parts in KEYPOINT_PARTS], np.uint8)
