"""What the live view's page shows of a run: the tracker, its state, the frame rate, the source.

The loop says, frame by frame, where the tracker is (:func:`frame_status`); the view measures
the rate at which frames reach it (:class:`FrameRate`) and serves both as ``/status.json``.
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np

#: [s] the frame rate is measured over the frames of the last this long.
RATE_WINDOW_S = 1.0

#: The states a frame can be in, as the page words them.
WAITING, ON_HAND, LOST, OFF_HAND = "waiting for a hand", "on the hand", "lost", "off the hand"


class FrameRate:
    """Frames per second over the last RATE_WINDOW_S; 0 once frames stop coming."""

    def __init__(self, window_s: float = RATE_WINDOW_S) -> None:
        self.window_s = window_s
        self.times: deque[float] = deque()

    def tick(self, now: float | None = None) -> None:
        self.times.append(time.monotonic() if now is None else now)
        self._drop(self.times[-1])

    def fps(self, now: float | None = None) -> float:
        self._drop(time.monotonic() if now is None else now)
        if len(self.times) < 2:
            return 0.0
        return (len(self.times) - 1) / max(self.times[-1] - self.times[0], 1e-9)

    def _drop(self, now: float) -> None:
        while self.times and self.times[0] <= now - self.window_s:
            self.times.popleft()


def frame_status(frames: int, result, waiting: bool = False,
                 on_true_hand: bool | None = None) -> dict:
    """The page's fields for the frame just tracked (``frames`` counted so far).

    ``state`` is :data:`ON_HAND` when the tracker has a position and does not say it is lost
    (and, with ``on_true_hand`` known, that position is on the true hand: :data:`OFF_HAND`
    otherwise), :data:`LOST` when it is lost or has no position, :data:`WAITING` before it
    starts.
    """
    has_position = (result is not None and not waiting
                    and bool(np.all(np.isfinite(np.asarray(result.centroid, float)))))
    lost = bool(result is None or waiting or result.lost)
    if waiting or (result is None and on_true_hand is None):
        state = WAITING
    elif lost or not has_position:
        state = LOST
    elif on_true_hand is False:
        state = OFF_HAND
    else:
        state = ON_HAND
    return {"frames": frames, "state": state, "lost": lost, "has_position": has_position,
            "on_true_hand": on_true_hand}
