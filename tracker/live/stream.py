"""A network camera's stream: MJPEG over HTTP or RTSP, read by OpenCV's FFmpeg, reconnected.

A URL is opened with bounded waits (OpenCV's open and read timeouts, so that an address nobody
answers is one line after OPEN_TIMEOUT_MS, never a hang). When the stream drops (the camera
reboots, the Wi-Fi blinks, the server closes the connection) it is opened again, up to
``Reconnect.attempts`` times with a doubling wait, each attempt announced in one line; frames
flow on from the new connection with the tracker's state kept. If it never comes back the
frames end and :attr:`Stream.ended` says why. Passwords in URLs are never printed.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import cv2
import numpy as np

from tracker.live.capture import SourceError, quiet_open, quiet_read
from tracker.params import check, rng_field

#: URL schemes read as network streams (FFmpeg's http and rtsp protocols).
SCHEMES = ("http", "https", "rtsp")
#: [ms] how long opening a stream, and then each frame, may take: a LAN camera answers in well
#: under a second; a drop is noticed this long after the last frame.
OPEN_TIMEOUT_MS, READ_TIMEOUT_MS = 5000, 5000
#: [fps] frame rate assumed when the stream does not say (MJPEG over HTTP carries none).
DEFAULT_FPS = 30.0


@dataclass(frozen=True)
class Reconnect:
    """How a dropped stream is opened again: ``attempts`` tries, waiting ``first_s`` before the
    first and ``factor`` times longer before each next one, at most ``max_s`` (the defaults
    wait 0.5, 1, 2, 4, 8, 8 s: about 24 s, a network camera's reboot or a router's)."""

    attempts: int = rng_field(0, 1000, 6, "tries after a drop; 0 ends the run at the first")
    first_s: float = rng_field(0.0, 60.0, 0.5, "[s] wait before the first try")
    factor: float = rng_field(1.0, 10.0, 2.0, "each wait this many times the one before")
    max_s: float = rng_field(0.0, 600.0, 8.0, "[s] longest wait")

    def __post_init__(self) -> None:
        check(self)

    def delay(self, attempt: int) -> float:
        """[s] the wait before try ``attempt`` (0-based)."""
        return min(self.first_s * self.factor ** attempt, self.max_s)


def is_url(spec: str) -> bool:
    """True for ``http://``, ``https://`` and ``rtsp://`` sources."""
    return re.match(rf"({'|'.join(SCHEMES)})://", spec, re.IGNORECASE) is not None


def redact(url: str) -> str:
    """``url`` with any password replaced by ``***`` (``rtsp://admin:***@cam/``)."""
    return re.sub(r"^([a-z]+://[^/@:]*):[^/@]*@", r"\1:***@", url, flags=re.IGNORECASE)


def _open(url: str) -> tuple[cv2.VideoCapture, np.ndarray]:
    cap, ok, bgr = quiet_open(url, cv2.CAP_FFMPEG,
                              (cv2.CAP_PROP_OPEN_TIMEOUT_MSEC, OPEN_TIMEOUT_MS,
                               cv2.CAP_PROP_READ_TIMEOUT_MSEC, READ_TIMEOUT_MS))
    if not ok:
        cap.release()
        raise SourceError(f"cannot open stream {redact(url)}: no MJPEG or RTSP video from it "
                          f"within {OPEN_TIMEOUT_MS / 1e3:g} s; check the address (open it in "
                          "a browser or VLC) and that the camera is on this network")
    return cap, bgr


class Stream:
    """An open network stream; :meth:`frames` yields BGR frames, reconnecting after drops.

    Raises ``SourceError`` when the URL cannot be opened (no retry: a wrong address should be
    said at once). ``announce`` gets one line per reconnect attempt and per return.
    """

    def __init__(self, url: str, reconnect: Reconnect | None = None,
                 announce: Callable[[str], None] = print) -> None:
        self.url, self.name = url, redact(url)
        self.policy = reconnect or Reconnect()
        self.announce = announce
        self.cap, self.first = _open(url)
        self.size = (self.first.shape[1], self.first.shape[0])
        fps = self.cap.get(cv2.CAP_PROP_FPS)
        # MJPEG over HTTP carries no rate (FFmpeg reports its 25 fps guess): assume a webcam's
        self.fps_given = not url.lower().startswith("http") and np.isfinite(fps) and fps > 0
        self.fps = float(fps) if self.fps_given else DEFAULT_FPS
        self.ended = "source ended"

    def frames(self) -> Iterator[np.ndarray]:
        count = 0
        pending: np.ndarray | None = self.first
        while True:
            bgr = pending if pending is not None else quiet_read(self.cap)
            pending = None
            if bgr is not None:
                count += 1
                yield bgr
                continue
            pending = self._reconnect(count)
            if pending is None:
                return

    def _reconnect(self, count: int) -> np.ndarray | None:
        """The first frame of a new connection, or None (``ended`` then says why)."""
        self.cap.release()
        n = self.policy.attempts
        for attempt in range(n):
            wait = self.policy.delay(attempt)
            self.announce(f"stream {self.name} dropped after {count} frames: reconnect attempt "
                          f"{attempt + 1} of {n} in {wait:g} s")
            time.sleep(wait)
            try:
                self.cap, bgr = _open(self.url)
            except SourceError:
                continue
            size = (bgr.shape[1], bgr.shape[0])
            if size != self.size:
                self.cap.release()
                self.ended = (f"stream came back at {size[0]}x{size[1]}, not "
                              f"{self.size[0]}x{self.size[1]}")
                return None
            self.announce(f"stream {self.name} back after {attempt + 1} attempt(s)")
            return bgr
        self.ended = (f"stream lost, {n} reconnect attempt{'s' if n > 1 else ''} failed" if n
                      else "stream ended")
        return None

    def close(self) -> None:
        self.cap.release()
