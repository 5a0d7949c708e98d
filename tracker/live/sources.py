"""Frame sources for live tracking: a camera, a video file, or a folder of images.

Every source yields RGB uint8 frames (converted once, from OpenCV's BGR). A camera is asked for
640x480 at 30 fps, the paper's webcam; what it actually delivers is reported. Opening a source
that is not there raises ``SourceError`` with one line saying what is wrong.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

#: The paper's webcam mode.
CAMERA_SIZE, CAMERA_FPS = (640, 480), 30.0
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
#: A camera that returns no frame this many times in a row has stopped.
CAMERA_RETRIES = 5


class SourceError(ValueError):
    """A source that cannot be opened or read."""


@dataclass
class Source:
    """An opened source: iterate it for RGB frames; ``describe`` says what it is."""

    kind: str  # "camera", "video" or "folder"
    name: str
    size: tuple[int, int]  # (w, h) of the first frame
    fps: float
    _cap: cv2.VideoCapture | None = None
    _files: list[Path] | None = None
    _first: np.ndarray | None = None

    def describe(self) -> str:
        w, h = self.size
        return f"{self.kind} {self.name}: {w}x{h} at {self.fps:g} fps"

    def frames(self) -> Iterator[np.ndarray]:
        """RGB frames until the source ends (a camera: until it stops delivering)."""
        if self._first is not None:
            first, self._first = self._first, None
            yield first
        if self._files is not None:
            for f in self._files[1:]:
                yield _read_image(f)
            return
        misses = 0
        while True:
            ok, bgr = self._cap.read()
            if not ok or bgr is None:
                misses += 1
                if self.kind != "camera" or misses >= CAMERA_RETRIES:
                    return
                continue
            misses = 0
            yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)

    def close(self) -> None:
        if self._cap is not None:
            self._cap.release()


def _read_image(path: Path) -> np.ndarray:
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise SourceError(f"cannot read image {path}: not an image file, or corrupt")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def open_source(spec: str) -> Source:
    """Open ``0`` / ``/dev/video0`` (camera), ``clip.mp4`` (video) or ``frames/`` (folder)."""
    path = Path(spec)
    if re.fullmatch(r"\d+", spec) or spec.startswith("/dev/video"):
        return _camera(int(spec) if spec.isdigit() else spec)
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        if not files:
            raise SourceError(f"folder {spec} holds no images ({', '.join(IMAGE_SUFFIXES)})")
        first = _read_image(files[0])
        return Source("folder", spec, (first.shape[1], first.shape[0]), CAMERA_FPS,
                      _files=files, _first=first)
    if not path.exists():
        raise SourceError(f"source {spec!r} does not exist: give a camera index (0), a device "
                          "(/dev/video0), a video file or a folder of images")
    cap, ok, bgr = _quiet_open(str(path))
    if not ok or bgr is None:
        cap.release()
        raise SourceError(f"cannot read video {spec}: not a video OpenCV can decode, or corrupt")
    fps = cap.get(cv2.CAP_PROP_FPS) or CAMERA_FPS
    return Source("video", spec, (bgr.shape[1], bgr.shape[0]), float(fps), _cap=cap,
                  _first=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """Silence file descriptor 2 (FFmpeg and V4L2 write there from C) for a moment."""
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


def _quiet_open(index: int | str) -> tuple[cv2.VideoCapture, bool, np.ndarray | None]:
    """Open and read the first frame without the backends' own messages on stderr: the error,
    if any, is ours to say in one line."""
    logging = cv2.utils.logging
    level = logging.getLogLevel()
    logging.setLogLevel(logging.LOG_LEVEL_SILENT)
    try:
        with _quiet_stderr():
            cap = cv2.VideoCapture(index)
            ok, bgr = cap.read() if cap.isOpened() else (False, None)
        return cap, ok, bgr
    finally:
        logging.setLogLevel(level)


def _camera(index: int | str) -> Source:
    cap, ok, bgr = _quiet_open(index)
    if not cap.isOpened():
        raise SourceError(f"no camera at {index!r}: check the index (0, 1, ...) or device path, "
                          "and that no other program holds it")
    cap.set(cv2.CAP_PROP_FRAME_WIDTH, CAMERA_SIZE[0])
    cap.set(cv2.CAP_PROP_FRAME_HEIGHT, CAMERA_SIZE[1])
    cap.set(cv2.CAP_PROP_FPS, CAMERA_FPS)
    ok, bgr = cap.read()  # the first frame in the requested mode
    if not ok or bgr is None:
        cap.release()
        raise SourceError(f"camera {index!r} opened but delivers no frames")
    fps = cap.get(cv2.CAP_PROP_FPS) or CAMERA_FPS
    return Source("camera", str(index), (bgr.shape[1], bgr.shape[0]), float(fps), _cap=cap,
                  _first=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
