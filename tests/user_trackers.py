"""Trackers as a user writes them (no base class, plain returns), for tests that bench them by
import path (``user_trackers:HoldStill``; tests/ is on sys.path, workers inherit it)."""

from __future__ import annotations


class HoldStill:
    """The README's example: it answers its start box's centre, frame after frame."""

    def __init__(self, margin: int = 0) -> None:
        self.margin = margin

    def init(self, frame, box):
        x, y, w, h = box
        self.centre = (x + w / 2, y + h / 2)

    def update(self, frame):
        return self.centre


class Crashes:
    """Raises (with a two-line message) on its third update."""

    def init(self, frame, box):
        self.n = 0

    def update(self, frame):
        self.n += 1
        if self.n == 3:
            raise RuntimeError("boom\nsecond line")
        return (100, 100)


class Scribbler:
    """Writes into the frame it is shown, which it must not be able to."""

    def init(self, frame, box):
        pass

    def update(self, frame):
        frame[0, 0] = 0


class NoUpdate:
    def init(self, frame, box):
        pass
