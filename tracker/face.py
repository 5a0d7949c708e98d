"""Faces: scikit-image's LBP frontal-face cascade, and a watch that keeps a tracker's face box.

OpenCV's headless wheel has no cascade classifier; scikit-image ships a frontal-face LBP cascade
(``skimage.data.lbp_frontal_face_cascade_filename()``). A search over a whole 640x480 frame
takes 0.04-0.11 s here, one in a window around a known face about 4 ms, so a tracker searches
every second or so (:class:`FaceWatch`) and holds the box between searches: a face moves little
in a second, and while a hand covers it the cascade misses it, but it is still there.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Frames are searched at this width [px] (the cascade's own scale steps cover the sizes); a
#: tracker's whole-frame searches at half of it, four times cheaper (40 ms): a webcam user's
#: face is still 40 px wide or more there.
SEARCH_WIDTH, WATCH_WIDTH = 640, 320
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

    def find(self, frame: np.ndarray, near: np.ndarray | None = None,
             everywhere: bool = True, width: int = SEARCH_WIDTH) -> np.ndarray | None:
        """The largest face's box (x, y, w, h) [px of ``frame``], or None.

        ``near``: a box the face was in lately; the face is first looked for around it, at
        sizes near its own (so that the same face is followed, not a larger one elsewhere),
        then, with ``everywhere``, in the whole frame, searched at ``width``.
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
            if not everywhere:
                return None
        boxes = self.find_all(frame, width)
        return boxes[np.argmax(boxes[:, 2] * boxes[:, 3])] if len(boxes) else None

    def find_all(self, frame: np.ndarray, width: int = SEARCH_WIDTH) -> np.ndarray:
        """(K, 4) boxes (x, y, w, h) [px of ``frame``] of every face in it, the frame searched
        at ``width`` [px] (faces from MIN_FACE_PX to MAX_FACE_PX at SEARCH_WIDTH)."""
        s = width / frame.shape[1]
        small = frame if s == 1 else cv2.resize(
            frame, (width, int(round(frame.shape[0] * s))), interpolation=cv2.INTER_AREA)
        k = width / SEARCH_WIDTH
        return self._search(small, MIN_FACE_PX * k, MAX_FACE_PX * k) / s

    def _search(self, image: np.ndarray, smallest: float, largest: float) -> np.ndarray:
        lo = int(max(smallest, MIN_FACE_PX // 2))
        hi = int(min(largest, *image.shape[:2]))
        if hi < lo:
            return np.zeros((0, 4))
        hits = self.cascade.detect_multi_scale(image, scale_factor=SCALE_STEP, step_ratio=1,
                                               min_size=(lo, lo), max_size=(hi, hi))
        return np.array([[d["c"], d["r"], d["width"], d["height"]] for d in hits],
                        float).reshape(-1, 4)


def face_region(box: np.ndarray, grow: float) -> np.ndarray:
    """(x0, y0, x1, y1) [px] of the face's skin around the cascade's ``box`` (x, y, w, h): the
    box grown by ``grow`` x its size on each side (the cascade's box runs from the brows to
    the mouth; forehead and chin lie outside it)."""
    x, y, w, h = np.asarray(box, np.float64)
    return np.array([x - grow * w, y - grow * h, x + (1 + grow) * w, y + (1 + grow) * h])


def inside(points: np.ndarray, region: np.ndarray | None) -> np.ndarray:
    """(N,) bool: the (N, 2) ``points`` [px] inside ``region`` (x0, y0, x1, y1); all False when
    there is no region."""
    p = np.asarray(points, np.float64).reshape(-1, 2)
    if region is None:
        return np.zeros(len(p), bool)
    x0, y0, x1, y1 = region
    return (p[:, 0] >= x0) & (p[:, 0] < x1) & (p[:, 1] >= y0) & (p[:, 1] < y1)


class FaceWatch:
    """The user's face box, kept up to date by a search every ``every`` frames.

    The first frame is searched whole; later searches look around the face last seen (4 ms),
    and while no face is known, the whole frame every ``whole_every`` frames, at WATCH_WIDTH
    (40 ms). A face the cascade misses (a hand over it, a turned head) is held ``hold``
    searches before it is dropped.
    """

    def __init__(self, every: int, hold: int, whole_every: int,
                 cascade: FaceCascade | None = None) -> None:
        self.cascade = cascade or FaceCascade()
        self.every, self.hold, self.whole_every = every, hold, whole_every
        self.box: np.ndarray | None = None
        self.frames = self.missed = 0

    def start(self, frame: np.ndarray) -> np.ndarray | None:
        self.box = self.cascade.find(frame, width=WATCH_WIDTH)
        self.frames = self.missed = 0
        return self.box

    def update(self, frame: np.ndarray) -> np.ndarray | None:
        """The face box for this frame (x, y, w, h) [px], or None."""
        self.frames += 1
        if self.frames % (self.every if self.box is not None else self.whole_every):
            return self.box
        found = self.cascade.find(frame, self.box, everywhere=self.box is None,
                                  width=WATCH_WIDTH)
        if found is not None:
            self.box, self.missed = found, 0
        elif self.box is not None:
            self.missed += 1
            if self.missed > self.hold:
                self.box, self.missed = None, 0
        return self.box
