"""Trackers as a user writes them (no base class, plain returns), for tests that bench them by
import path (``user_trackers:HoldStill``; tests/ is on sys.path, workers inherit it)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from tracker.api import Tracker, TrackResult

#: The environment variable naming the folder where Announces leaves a file for its process.
INSIDE = "HANDSIM_TEST_INSIDE"


class HoldStill:
    """The README's example: it answers its start box's centre, frame after frame."""

    def __init__(self, margin: int = 0) -> None:
        self.margin = margin

    def init(self, frame, box):
        x, y, w, h = box
        self.centre = (x + w / 2, y + h / 2)

    def update(self, frame):
        return self.centre


class Announces(HoldStill):
    """HoldStill that, as it starts on a sequence, leaves a file named for its process id in
    the folder $HANDSIM_TEST_INSIDE: a test sees which processes are busy with a sequence."""

    def init(self, frame, box):
        Path(os.environ[INSIDE], str(os.getpid())).touch()
        super().init(frame, box)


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


class Drawer(HoldStill):
    """HoldStill that paints an 80 px square at its centre into each frame it is shown, first
    making the frame writeable (the usual answer to "assignment destination is read-only")."""

    def update(self, frame):
        frame.setflags(write=True)
        x, y = (int(v) for v in self.centre)
        frame[max(y - 40, 0):y + 40, max(x - 40, 0):x + 40] = (255, 0, 255)
        return self.centre


class NeverAnswers:
    """Answers None (lost) from its first update on."""

    def init(self, frame, box):
        pass

    def update(self, frame):
        return None


class Answers:
    """Answers ``TrackResult(**fields)`` over a valid one at its start box's centre: a tracker
    that breaks the protocol in one field (``Answers(centroid=(nan, 1.0))``)."""

    def __init__(self, **fields) -> None:
        self.fields = fields

    def init(self, frame, box):
        x, y, w, h = box
        self.centre, self.box = (x + w / 2, y + h / 2), tuple(box)

    def update(self, frame):
        ok = {"centroid": self.centre, "box": self.box, "points": np.zeros((0, 2), np.float32),
              "groups": np.zeros(0, np.int8), "lost": False}
        fields = {k: np.asarray(v) if k in ("points", "groups") else v
                  for k, v in {**ok, **self.fields}.items()}
        return TrackResult(**fields)


class Dies(HoldStill):
    """HoldStill that, on its ``at``-th update, ends or stalls the process it runs in, as
    ``how`` says: exit (sys.exit()), systemexit (raise SystemExit(3)), interrupt (raise
    KeyboardInterrupt), os_exit (os._exit(3)), segfault (reads address 0), sigkill, hang (a
    call that never returns, deaf to SIGTERM), or slow (``seconds`` a frame from then on).
    Then, if $HANDSIM_TEST_INSIDE is set, it leaves there a file named for its process id."""

    def __init__(self, how: str = "segfault", at: int = 3, seconds: float = 0.0) -> None:
        super().__init__()
        self.how, self.at, self.seconds, self.n = how, at, seconds, 0

    def update(self, frame):
        import ctypes
        import signal
        import sys
        import threading
        import time

        self.n += 1
        if self.n == self.at and INSIDE in os.environ:
            Path(os.environ[INSIDE], str(os.getpid())).touch()
        if self.n >= self.at:
            if self.how == "slow":
                time.sleep(self.seconds)  # the tracker's own slowness, what the bench must bear
            elif self.n == self.at:
                if self.how == "hang":
                    signal.signal(signal.SIGTERM, signal.SIG_IGN)
                    threading.Event().wait()
                {"exit": sys.exit, "os_exit": lambda: os._exit(3),
                 "segfault": lambda: ctypes.string_at(0),
                 "sigkill": lambda: signal.raise_signal(signal.SIGKILL)}.get(
                    self.how, lambda: None)()
                if self.how == "systemexit":
                    raise SystemExit(3)
                if self.how == "interrupt":
                    raise KeyboardInterrupt
        return super().update(frame)


#: The environment variable that, while set, breaks BrokenWhile.
BROKEN = "HANDSIM_TEST_BROKEN"


class BrokenWhile(HoldStill):
    """HoldStill that raises while $HANDSIM_TEST_BROKEN is set: a plugin before and after its
    fix, under one name and the same parameters."""

    def update(self, frame):
        if BROKEN in os.environ:
            raise RuntimeError("broken")
        return super().update(frame)


class DrawerSubclass(Tracker):
    """Drawer written on the API's base class: the bench runs it as it is, not behind the
    adapter for plain objects. It paints its box into each frame it is shown."""

    def _init(self, frame, box):
        self.box = box
        return self._update(None)

    def _update(self, frame):
        x, y, w, h = self.box
        if frame is not None:
            frame.setflags(write=True)
            frame[int(y):int(y + h), int(x):int(x + w)] = (255, 0, 255)
        return TrackResult((x + w / 2, y + h / 2), self.box, np.zeros((0, 2), np.float32),
                           np.zeros(0, np.int8), False)


class Drifts(HoldStill):
    """HoldStill whose answer drifts right by ``step`` px a frame: it leaves any hand within a
    few frames, and does so again after each start (VOT's protocol fails it again and again)."""

    def __init__(self, step: float = 12.0) -> None:
        super().__init__()
        self.step = step

    def init(self, frame, box):
        super().init(frame, box)
        self.size = (box[2], box[3])

    def update(self, frame):
        self.centre = (self.centre[0] + self.step, self.centre[1])
        return (self.centre[0] - self.size[0] / 2, self.centre[1] - self.size[1] / 2, *self.size)


class OnlyOnce(Drifts):
    """Drifts that refuses to be made twice in a process (``OnlyOnce.made`` counts): a
    tracker whose second instance, which VOT's protocol makes, cannot start."""

    made = 0

    def __init__(self) -> None:
        super().__init__()
        OnlyOnce.made += 1
        if OnlyOnce.made > 1:
            raise RuntimeError("only one instance")
