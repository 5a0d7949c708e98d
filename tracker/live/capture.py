"""OpenCV capture plumbing shared by the sources: the one-line error, and quiet opens and reads.

FFmpeg and V4L2 write their own messages to file descriptor 2 from C (a dropped stream, a
missing device); the live sources say what went wrong in one line of their own instead.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator, Sequence

import cv2
import numpy as np


class SourceError(ValueError):
    """A source that cannot be opened or read."""


@contextlib.contextmanager
def quiet_stderr() -> Iterator[None]:
    """Silence file descriptor 2 and OpenCV's own log for a moment."""
    logging = cv2.utils.logging
    level = logging.getLogLevel()
    logging.setLogLevel(logging.LOG_LEVEL_SILENT)
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
        logging.setLogLevel(level)


def quiet_open(target: int | str, api: int = cv2.CAP_ANY, params: Sequence[int] = ()
               ) -> tuple[cv2.VideoCapture, bool, np.ndarray | None]:
    """Open ``target`` with backend ``api`` (and its open ``params``) and read the first frame,
    quietly: ``(capture, ok, first BGR frame or None)``."""
    with quiet_stderr():
        cap = cv2.VideoCapture(target, api, list(params)) if params else \
            cv2.VideoCapture(target, api)
        ok, bgr = cap.read() if cap.isOpened() else (False, None)
    return cap, ok and bgr is not None, bgr


def quiet_read(cap: cv2.VideoCapture) -> np.ndarray | None:
    """The next BGR frame, or None, without the backend's messages."""
    with quiet_stderr():
        ok, bgr = cap.read()
    return bgr if ok else None
