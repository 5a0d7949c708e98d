"""OpenCV capture plumbing shared by the sources: the one-line error, names OpenCV can take,
and quiet opens and reads.

FFmpeg and V4L2 write their own messages to file descriptor 2 from C (a dropped stream, a
missing device); the live sources say what went wrong in one line of their own instead. OpenCV
takes names as UTF-8 and crashes the process (a segfault) on any other byte, and blocks in C,
deaf to signals, on a FIFO or a device it is handed as a file: :func:`opencv_name` and
:func:`opencv_input` refuse those first.
"""

from __future__ import annotations

import contextlib
import os
import stat
import sys
from collections.abc import Iterator, Sequence

import cv2
import numpy as np


class SourceError(ValueError):
    """A source that cannot be opened or read."""


def shown(path: str | os.PathLike) -> str:
    """``path`` printable: a byte that is not UTF-8 as ``\\xNN``."""
    return os.fsencode(path).decode("utf-8", "backslashreplace")


def opencv_name(path: str | os.PathLike) -> str:
    """``path`` as the str OpenCV takes; ``SourceError`` if it holds a byte that is not UTF-8
    (or a NUL), which would crash OpenCV."""
    name = os.fspath(path)
    try:
        name.encode("utf-8")
    except UnicodeEncodeError:
        raise SourceError(f"{shown(name)}: the name holds a byte that is not UTF-8, which "
                          "OpenCV cannot take; rename the file (or its folder)") from None
    if "\0" in name:
        raise SourceError(f"{name!r}: a name cannot hold a NUL character")
    return name


def kind(mode: int) -> str:
    """What a ``st_mode`` that is neither a file nor a folder is, in words."""
    return "a FIFO (named pipe)" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) \
        else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a folder" \
        if stat.S_ISDIR(mode) else "not a regular file"


def opencv_input(path: str | os.PathLike, folder: bool = False) -> str:
    """``path`` as a name OpenCV can read: a regular file (or, with ``folder``, a folder) or
    nothing at all (the caller says so); ``SourceError`` for a FIFO, socket or device, on which
    OpenCV would block, and for a name it cannot take."""
    name = opencv_name(path)
    try:
        mode = os.stat(name).st_mode
    except FileNotFoundError:
        return name
    except OSError as exc:
        raise SourceError(f"cannot read {name}: {exc.strerror.lower()}") from None
    if not (stat.S_ISREG(mode) or folder and stat.S_ISDIR(mode)):
        raise SourceError(f"{name} is {kind(mode)}, not a file OpenCV can read; give a video "
                          "file" + (" or a folder of images" if folder else "")
                          + " (a camera: its index, 0, or /dev/videoN)")
    return name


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
    if isinstance(target, str):
        target = opencv_name(target)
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
