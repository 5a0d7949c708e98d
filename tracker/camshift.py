"""CamShift (Bradski 1998) as OpenCV implements it, on the hue-saturation back-projection.

The back-projection (the cost of a frame) covers the window grown by ``search_factor``.
``downsample`` k > 1 computes it on every k-th pixel only: a little faster, but the coarser
window changes CamShift's behaviour and shortens its tracks, so the default is OpenCV's full
resolution (docs/tuning.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tracker import colour
from tracker.api import Tracker, TrackResult
from tracker.params import check, rng_field


@dataclass(frozen=True)
class CamShiftParams:
    """OpenCV's camshift sample settings, and when to call the target lost."""

    iterations: int = rng_field(1, 100, 10, "mean-shift iterations per frame")
    epsilon: float = rng_field(0.0, 100.0, 1.0, "[px] stop when the window moves less")
    search_factor: float = rng_field(1.0, 10.0, 2.0, "back-projection over window x this")
    lost_below: float = rng_field(0.0, 255.0, 16.0, "lost when the window's mean is less")
    min_size: float = rng_field(1.0, 1000.0, 6.0, "[px] lost when the window is narrower")
    downsample: int = rng_field(1, 8, 1, "back-projection on every downsample-th pixel")

    def __post_init__(self) -> None:
        check(self)


class CamShift(Tracker):
    """OpenCV's ``cv2.CamShift`` on a search region around the last window."""

    name = "camshift"

    def __init__(self, params: CamShiftParams | None = None) -> None:
        super().__init__()
        self.p = params or CamShiftParams()

    def _init(self, frame: np.ndarray, box) -> TrackResult:
        self.model = colour.learn_hue_sat(frame, box)
        x, y, w, h = box
        self.window = (int(x), int(y), max(int(round(w)), 1), max(int(round(h)), 1))
        self.centre = (x + w / 2, y + h / 2)
        return self._result(False)

    def _update(self, frame: np.ndarray) -> TrackResult:
        H, W = frame.shape[:2]
        x, y, w, h = self.window
        f, k = self.p.search_factor, self.p.downsample
        sx0, sy0 = max(int(x - (f - 1) * w / 2), 0), max(int(y - (f - 1) * h / 2), 0)
        sx1 = min(int(x + w + (f - 1) * w / 2) + 1, W)
        sy1 = min(int(y + h + (f - 1) * h / 2) + 1, H)
        # Every k-th pixel: a colour histogram look-up needs no anti-aliasing.
        bp = self.model.backproject(np.ascontiguousarray(frame[sy0:sy1:k, sx0:sx1:k]))
        local = ((x - sx0) // k, (y - sy0) // k, max(w // k, 1), max(h // k, 1))
        crit = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, self.p.iterations,
                self.p.epsilon / k)
        rect, (lx, ly, lw, lh) = cv2.CamShift(bp, local, crit)
        self.window = (lx * k + sx0, ly * k + sy0, lw * k, lh * k)
        self.centre = ((rect[0][0] + 0.5) * k - 0.5 + sx0, (rect[0][1] + 0.5) * k - 0.5 + sy0)
        inside = bp[ly:ly + lh, lx:lx + lw]
        lost = (min(lw, lh) * k < self.p.min_size or inside.size == 0
                or cv2.mean(inside)[0] < self.p.lost_below)
        return self._result(bool(lost))

    def _result(self, lost: bool) -> TrackResult:
        x, y, w, h = self.window
        return TrackResult((float(self.centre[0]), float(self.centre[1])),
                           (float(x), float(y), float(w), float(h)), np.zeros((0, 2), np.float32),
                           np.zeros(0, np.int8), lost)
