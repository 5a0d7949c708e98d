"""How alike a colour tracker sees the hand and the face: the overlap of their hue-saturation
histograms, for the sim-to-real gap (:mod:`~handsim.eval.fidelity.meter`).

``hs_overlap`` is the Bhattacharyya coefficient sum(sqrt(p q)) of the two regions' normalised
2-D hue-saturation histograms (OpenCV's 8-bit HSV, HS_BINS bins, pixels under HS_MIN_SAT
saturation or HS_MIN_VAL value left out, where hue means nothing: the histogram of OpenCV's
camshift sample, which CamShift and MSEPF follow): 1 for the same colours, 0 for none in common.
Each region is the inner half of its box without the pixels of the other's whole box, so a hand
near the face does not lend the face its own pixels. It reads the skins' tints and how their
colour spreads: with the shading under a mixed light, with the camera's colour noise, with what
else the boxes hold (eyes, brows, the background between fingers).

Frames where the hand lies over the face give no sample (the meter's ``at_face``): there the
two boxes share their pixels, and the overlap would measure where the hand is, not its colour.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Hue-saturation bins (hue 0-180, saturation 0-256 in OpenCV's 8-bit HSV), as OpenCV's camshift
#: sample and the trackers' hue-saturation model use.
HS_BINS, HS_RANGES = (30, 32), [0, 180, 0, 256]
#: Pixels with less saturation or value than this [0-255] carry no hue and are left out.
HS_MIN_SAT, HS_MIN_VAL = 30, 32
#: A region with fewer valid pixels than this gives no sample: its histogram is mostly empty bins.
MIN_PIXELS = 50


def hs_histogram(rgb: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray | None:
    """The normalised (HS_BINS) hue-saturation histogram of an (h, w, 3) RGB crop's valid pixels
    (``mask``: uint8, nonzero where a pixel counts), or None with fewer than MIN_PIXELS."""
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
    valid = cv2.inRange(hsv, (0, HS_MIN_SAT, HS_MIN_VAL), (180, 255, 255))
    if mask is not None:
        valid = cv2.bitwise_and(valid, mask)
    n = cv2.countNonZero(valid)
    if n < MIN_PIXELS:
        return None
    return cv2.calcHist([hsv], [0, 1], valid, list(HS_BINS), HS_RANGES).astype(np.float64) / n


def bhattacharyya(p: np.ndarray, q: np.ndarray) -> float:
    """The Bhattacharyya coefficient of two normalised histograms, in [0, 1]."""
    return float(np.sqrt(p * q).sum())


def inner_half(box, shape) -> tuple[int, int, int, int] | None:
    """The inner half (by side) of box (x, y, w, h), clipped to a frame of ``shape``, as slice
    bounds (x0, y0, x1, y1): where the meter samples a region's colour, away from its edge."""
    if box is None or not np.all(np.isfinite(box)) or box[2] < 4 or box[3] < 4:
        return None
    x, y, w, h = (float(v) for v in box)
    x0, y0 = int(max(x + w / 4, 0)), int(max(y + h / 4, 0))
    x1, y1 = int(min(x + 3 * w / 4, shape[1])), int(min(y + 3 * h / 4, shape[0]))
    return (x0, y0, x1, y1) if x1 - x0 >= 2 and y1 - y0 >= 2 else None


def _without(region, other_box) -> np.ndarray:
    """uint8 mask over ``region`` (x0, y0, x1, y1): 255 except inside ``other_box`` (x, y, w, h)."""
    x0, y0, x1, y1 = region
    mask = np.full((y1 - y0, x1 - x0), 255, np.uint8)
    if other_box is not None and np.all(np.isfinite(other_box)):
        ox, oy, ow, oh = (float(v) for v in other_box)
        cx0, cy0 = int(np.clip(np.floor(ox) - x0, 0, x1 - x0)), int(np.clip(np.floor(oy) - y0, 0,
                                                                         y1 - y0))
        cx1 = int(np.clip(np.ceil(ox + ow) - x0, 0, x1 - x0))
        cy1 = int(np.clip(np.ceil(oy + oh) - y0, 0, y1 - y0))
        mask[cy0:cy1, cx0:cx1] = 0
    return mask


def hs_overlap(frame: np.ndarray, hand_box, face_box) -> float:
    """``hs_overlap`` of one RGB frame (see the module docstring) for the hand and face boxes
    (x, y, w, h) in its pixels; NaN where either region is missing or holds too few valid
    pixels."""
    hand, face = inner_half(hand_box, frame.shape), inner_half(face_box, frame.shape)
    if hand is None or face is None:
        return float("nan")
    hists = []
    for (x0, y0, x1, y1), other in ((hand, face_box), (face, hand_box)):
        hists.append(hs_histogram(frame[y0:y1, x0:x1], _without((x0, y0, x1, y1), other)))
    if hists[0] is None or hists[1] is None:
        return float("nan")
    return bhattacharyya(*hists)
