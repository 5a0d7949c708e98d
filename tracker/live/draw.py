"""Drawing a tracker's state over a frame: features by sub-flock, box and centroid."""

from __future__ import annotations

import cv2
import numpy as np

from tracker.api import TrackResult

#: RGB colours of sub-flocks 0 and 1, the centroid, and the start box.
GROUP_COLOURS = ((255, 220, 0), (255, 0, 255))
CENTROID, START_BOX, LOST = (255, 40, 40), (0, 255, 0), (255, 0, 0)


def annotate(frame: np.ndarray, result: TrackResult | None, start_box=None,
             label: str = "") -> np.ndarray:
    """A copy of ``frame`` with the result (or the start box while waiting) drawn on it."""
    img = frame.copy()
    if start_box is not None:
        x, y, w, h = (int(v) for v in start_box)
        cv2.rectangle(img, (x, y), (x + w, y + h), START_BOX, 2)
        cv2.putText(img, "hold an open hand here", (x, max(y - 6, 12)),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.45, START_BOX, 1, cv2.LINE_AA)
    if result is not None:
        for (px, py), g in zip(result.points, result.groups, strict=True):
            cv2.circle(img, (int(px), int(py)), 2, GROUP_COLOURS[int(g) % 2], -1, cv2.LINE_AA)
        x, y, w, h = (int(v) for v in result.box)
        colour = LOST if result.lost else CENTROID
        cv2.rectangle(img, (x, y), (x + w, y + h), colour, 1)
        cv2.circle(img, (int(result.centroid[0]), int(result.centroid[1])), 7, colour, -1,
                   cv2.LINE_AA)
    if label:
        cv2.putText(img, label, (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1,
                    cv2.LINE_AA)
    return img
