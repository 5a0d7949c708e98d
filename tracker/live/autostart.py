"""Starting without ground truth, as HandVu does: wait for a hand held in a box.

The box sits where an unmirrored webcam sees a raised right hand (left of centre, at face
height) and is about a hand's size at 0.6 m (0.2 x 0.35 of the frame). Tracking starts once
skin fills at least half of the box (an open hand covers 55-65 % of its bounding box; the
background should cover less than 50 %) in every frame for half a second, with the box's grey
level changing by less than 10 levels per frame on average (a hand held still; a passer-by or
a waving hand does not start the tracker). Skin is the YCrCb rule of Chai & Ngan (1999):
133 <= Cr <= 173 and 77 <= Cb <= 127, chosen because no colour model exists before the start.
After a loss the tracker waits in the box again.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tracker.params import check, rng_field

CR_RANGE, CB_RANGE = (133, 173), (77, 127)


@dataclass(frozen=True)
class AutoStartParams:
    """Where the start box is (fractions of the frame) and when the hand counts as there."""

    x: float = rng_field(0.0, 1.0, 0.14, "box left, fraction of the frame width")
    y: float = rng_field(0.0, 1.0, 0.22, "box top, fraction of the frame height")
    w: float = rng_field(0.01, 1.0, 0.2, "box width, fraction of the frame width")
    h: float = rng_field(0.01, 1.0, 0.35, "box height, fraction of the frame height")
    fill: float = rng_field(0.0, 1.0, 0.5, "share of skin pixels in the box")
    hold_s: float = rng_field(0.0, 60.0, 0.5, "[s] the box must stay filled this long")
    max_change: float = rng_field(0.0, 255.0, 10.0, "mean grey change per frame, a still hand")

    def __post_init__(self) -> None:
        check(self)
        if self.x + self.w > 1 or self.y + self.h > 1:
            raise ValueError("AutoStartParams: the box must lie inside the frame "
                             f"(x + w <= 1 and y + h <= 1), got x={self.x}, w={self.w}, "
                             f"y={self.y}, h={self.h}")


def skin_mask(rgb: np.ndarray) -> np.ndarray:
    """(h, w) bool skin pixels by the YCrCb rule."""
    ycc = cv2.cvtColor(rgb, cv2.COLOR_RGB2YCrCb)
    return cv2.inRange(ycc, (0, CR_RANGE[0], CB_RANGE[0]), (255, CR_RANGE[1], CB_RANGE[1])) > 0


class AutoStart:
    """Feed it frames; :meth:`update` says when a hand has been held in :attr:`box`."""

    def __init__(self, size: tuple[int, int], fps: float,
                 params: AutoStartParams | None = None) -> None:
        p = params or AutoStartParams()
        W, H = size
        self.box = (int(p.x * W), int(p.y * H), max(int(p.w * W), 4), max(int(p.h * H), 4))
        self.p = p
        self.needed = max(1, int(round(p.hold_s * fps)))
        self.reset()

    def reset(self) -> None:
        self.count = 0
        self.prev: np.ndarray | None = None

    def update(self, frame: np.ndarray) -> bool:
        """True once the box has held a still hand for ``hold_s``."""
        x, y, w, h = self.box
        patch = np.ascontiguousarray(frame[y:y + h, x:x + w])
        gray = cv2.cvtColor(patch, cv2.COLOR_RGB2GRAY)
        filled = skin_mask(patch).mean() >= self.p.fill
        still = self.prev is None or cv2.absdiff(gray, self.prev).mean() < self.p.max_change
        self.prev = gray
        self.count = self.count + 1 if filled and still else 0
        return self.count >= self.needed
