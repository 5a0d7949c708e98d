"""The truth an env reports for each hand, and the truth drawn over a frame.

:func:`hand_info` gives one hand's ``info`` keys from its truth and its layer (the target's
``hand_*``, the other hand's ``other_hand_*``); :func:`overlay` draws the hands' outlines, the
target's box and centroid and the tracker's last answer over a frame (``render_mode =
"rgb_array"``).
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np

from handsim.render import ground_truth as gt
from handsim.render.arm import LayerTruth

#: Overlay colours (RGB): the target's truth, the other hand's outline, the tracker's answer,
#: the caption.
TARGET_RGB, OTHER_RGB, ANSWER_RGB, CAPTION_RGB = (0, 255, 0), (255, 160, 0), (255, 40, 40), \
    (255, 255, 0)


def hand_info(truth: gt.HandTruth, layer: LayerTruth, frame_shape: tuple[int, int],
              prefix: str = "hand_", always_placed: bool = False) -> dict[str, Any]:
    """A hand's centroid, box, visible fraction, keypoints and their visibility as ``info``
    keys under ``prefix``. The centroid is NaN where no pixel is visible, or with
    ``always_placed`` the keypoints' centroid there (where the hand is, out of sight)."""
    centroid = np.array(truth.centroid, dtype=np.float64)
    if always_placed and truth.visible_fraction == 0:
        centroid = np.asarray(layer.keypoints, np.float64).mean(axis=0)
    return {f"{prefix}centroid": centroid,
            f"{prefix}bbox": np.array(truth.bbox, dtype=np.int64),
            f"{prefix}visible_fraction": float(truth.visible_fraction),
            f"{prefix}keypoints": np.array(layer.keypoints, dtype=np.float64),
            f"{prefix}keypoints_visible": gt.keypoint_visibility(layer, frame_shape)}


def _outline(img: np.ndarray, truth: gt.HandTruth, colour: tuple[int, int, int]) -> None:
    mask = gt.full_mask(truth, img.shape[:2]).astype(np.uint8)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    cv2.drawContours(img, contours, -1, colour, 1, cv2.LINE_AA)


def overlay(frame: np.ndarray, truth: gt.HandTruth, other: gt.HandTruth | None,
            answer: np.ndarray | None, caption: str) -> np.ndarray:
    """A copy of ``frame`` with the truth drawn over it (see the module docstring)."""
    img = frame.copy()
    _outline(img, truth, TARGET_RGB)
    if other is not None and other.visible_fraction > 0:
        _outline(img, other, OTHER_RGB)
    if truth.visible_fraction > 0:
        x, y, w, h = truth.bbox
        cv2.rectangle(img, (x, y), (x + w, y + h), TARGET_RGB, 1)
        cv2.drawMarker(img, tuple(int(round(v)) for v in truth.centroid), TARGET_RGB,
                       cv2.MARKER_CROSS, 14, 2)
    if answer is not None:
        cv2.circle(img, tuple(int(round(v)) for v in answer), 6, ANSWER_RGB, 2, cv2.LINE_AA)
    cv2.putText(img, caption, (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, CAPTION_RGB, 1,
                cv2.LINE_AA)
    return img
