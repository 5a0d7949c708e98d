"""KLT features: selection in the start box and pyramidal Lucas-Kanade on a region of interest.

HandVu's settings, converted to ``cv2``: the old API's 11 x 11 window is a half-width, so
``winSize=(23, 23)``; 3 pyramid levels; stop at 20 iterations or eps 0.03. HandVu drops a
feature whose sqrt(SSD) over the window exceeds 1150, i.e. an RMS difference of
1150 / 23 = 50 grey levels; ``cv2`` reports the mean absolute difference per pixel, which is at
most the RMS, so 50 is the comparable limit. Corners are searched in the box only, and the
flow runs on a crop around the flock: both cost a fraction of the full frame's (docs/tuning.md).
Pyramids are rebuilt per call: passing ``buildOpticalFlowPyramid`` output fails in Python
(opencv #4777).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

CORNER_QUALITY, CORNER_MIN_DISTANCE = 0.1, 3  # HandVu
SUBPIX_WIN, SUBPIX_CRITERIA = (2, 2), (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 10, 0.1)


@dataclass(frozen=True)
class LKSettings:
    """Pyramidal Lucas-Kanade settings (HandVu's, in ``cv2`` terms)."""

    win: int = 23
    levels: int = 3
    iterations: int = 20
    eps: float = 0.03
    max_error: float = 50.0

    @property
    def criteria(self) -> tuple[int, int, float]:
        return (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, self.iterations, self.eps)

    @property
    def reach(self) -> int:
        """Largest displacement [px] the pyramid can follow: half a window at the top level."""
        return (self.win // 2) * (2**self.levels)


def corners_in_box(gray: np.ndarray, box: tuple[int, int, int, int], count: int
                   ) -> np.ndarray:
    """(M, 2) float32 corners (x, y) of ``gray`` inside ``box`` (x0, y0, x1, y1), best first."""
    x0, y0, x1, y1 = box
    found = cv2.goodFeaturesToTrack(gray[y0:y1, x0:x1], count, CORNER_QUALITY,
                                    CORNER_MIN_DISTANCE)
    if found is None:
        return np.zeros((0, 2), np.float32)
    return found.reshape(-1, 2) + np.array([x0, y0], np.float32)


def refine(gray: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Sub-pixel corner positions (``cornerSubPix``, HandVu's 5 x 5 window, 10 iterations)."""
    if len(points) == 0:
        return points.astype(np.float32)
    pts = np.ascontiguousarray(points, np.float32).reshape(-1, 1, 2)
    cv2.cornerSubPix(gray, pts, SUBPIX_WIN, (-1, -1), SUBPIX_CRITERIA)
    return pts.reshape(-1, 2)


def roi(points: np.ndarray, extra: tuple[float, float, float, float], margin: int,
        shape: tuple[int, ...]) -> tuple[int, int, int, int]:
    """Crop (x0, y0, x1, y1) covering ``points`` and box ``extra`` (x, y, w, h) plus ``margin``."""
    H, W = shape[:2]
    x, y, w, h = extra
    lo = np.minimum(points.min(0), (x, y)) - margin
    hi = np.maximum(points.max(0), (x + w, y + h)) + margin
    x0, y0 = int(max(np.floor(lo[0]), 0)), int(max(np.floor(lo[1]), 0))
    x1, y1 = int(min(np.ceil(hi[0]), W)), int(min(np.ceil(hi[1]), H))
    return x0, y0, max(x1, x0 + 1), max(y1, y0 + 1)


def track(prev: np.ndarray, curr: np.ndarray, points: np.ndarray, origin: tuple[int, int],
          lk: LKSettings, guess: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Track (N, 2) frame points from crop ``prev`` to crop ``curr`` (both at ``origin``).

    ``guess`` (2,) [px], if given, is the expected displacement: the search starts there
    (``OPTFLOW_USE_INITIAL_FLOW``), so motion beyond the pyramid's reach is followed when it is
    predicted. Returns the new positions (N, 2) float32 in frame pixels and a (N,) bool: status
    1 and error under ``lk.max_error``. Failed points keep their old position.
    """
    o = np.array(origin, np.float32)
    p0 = (points.astype(np.float32) - o).reshape(-1, 1, 2)
    flags, p1 = 0, None
    if guess is not None:
        flags, p1 = cv2.OPTFLOW_USE_INITIAL_FLOW, p0 + np.asarray(guess, np.float32)
    p1, status, err = cv2.calcOpticalFlowPyrLK(prev, curr, p0, p1, winSize=(lk.win, lk.win),
                                               maxLevel=lk.levels, criteria=lk.criteria,
                                               flags=flags)
    ok = (status.ravel() == 1) & (err.ravel() < lk.max_error)
    new = np.where(ok[:, None], p1.reshape(-1, 2) + o, points)
    return new.astype(np.float32), ok
