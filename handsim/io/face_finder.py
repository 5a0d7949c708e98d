"""Faces in real frames, found by scikit-image's LBP frontal-face cascade.

OpenCV's headless wheel has no cascade classifier; scikit-image ships a frontal-face LBP cascade
(``skimage.data.lbp_frontal_face_cascade_filename()``). A search over a 640x480 frame takes
0.08-0.12 s here, so callers search some frames and smooth or hold the box between them.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Frames are searched at this width [px] (the cascade's own scale steps cover the sizes).
SEARCH_WIDTH = 640
#: Face sizes searched [px at SEARCH_WIDTH]; the scale step between search sizes.
MIN_FACE_PX, MAX_FACE_PX, SCALE_STEP = 40, 400, 1.2
#: Around a recent face: this many of its sizes on each side, faces of these sizes relative.
NEAR_MARGIN, NEAR_SIZES = 0.6, (0.7, 1.45)


class FaceCascade:
    """The cascade, loaded once; :meth:`find` gives the largest face in a frame."""

    def __init__(self) -> None:
        from skimage import data
        from skimage.feature import Cascade

        self.cascade = Cascade(data.lbp_frontal_face_cascade_filename())

    def find(self, frame: np.ndarray, near: np.ndarray | None = None) -> np.ndarray | None:
        """The largest face's box (x, y, w, h) [px of ``frame``], or None.

        ``near``: a box the face was in lately; the face is first looked for around it, at
        sizes near its own (so that the same face is followed, not a larger one elsewhere),
        then everywhere.
        """
        if near is not None and np.all(np.isfinite(near)):
            x, y, w, h = near
            x0, y0 = int(max(x - NEAR_MARGIN * w, 0)), int(max(y - NEAR_MARGIN * h, 0))
            x1 = int(min(x + (1 + NEAR_MARGIN) * w, frame.shape[1]))
            y1 = int(min(y + (1 + NEAR_MARGIN) * h, frame.shape[0]))
            if x1 - x0 > MIN_FACE_PX and y1 - y0 > MIN_FACE_PX:
                found = self._search(np.ascontiguousarray(frame[y0:y1, x0:x1]),
                                     w * NEAR_SIZES[0], w * NEAR_SIZES[1])
                if len(found):
                    best = found[np.argmax(found[:, 2] * found[:, 3])]
                    return best + np.array([x0, y0, 0, 0], float)
        boxes = self.find_all(frame)
        return boxes[np.argmax(boxes[:, 2] * boxes[:, 3])] if len(boxes) else None

    def find_all(self, frame: np.ndarray) -> np.ndarray:
        """(K, 4) boxes (x, y, w, h) [px of ``frame``] of every face in it."""
        s = SEARCH_WIDTH / frame.shape[1]
        small = frame if s == 1 else cv2.resize(
            frame, (SEARCH_WIDTH, int(round(frame.shape[0] * s))), interpolation=cv2.INTER_AREA)
        return self._search(small, MIN_FACE_PX, MAX_FACE_PX) / s

    def _search(self, image: np.ndarray, smallest: float, largest: float) -> np.ndarray:
        lo = int(max(smallest, MIN_FACE_PX // 2))
        hi = int(min(largest, *image.shape[:2]))
        if hi < lo:
            return np.zeros((0, 4))
        hits = self.cascade.detect_multi_scale(image, scale_factor=SCALE_STEP, step_ratio=1,
                                               min_size=(lo, lo), max_size=(hi, hi))
        return np.array([[d["c"], d["r"], d["width"], d["height"]] for d in hits],
                        float).reshape(-1, 4)
