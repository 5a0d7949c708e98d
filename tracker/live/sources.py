"""Frame sources for live tracking: a camera, a network stream, a video file, or a folder.

Every source yields RGB uint8 frames (converted once, from OpenCV's BGR). A camera is asked for
640x480 at 30 fps, the paper's webcam; what it actually delivers is reported. A network camera
is an ``http://`` (MJPEG) or ``rtsp://`` URL, reconnected when it drops
(:mod:`tracker.live.stream`). Opening a source that is not there raises ``SourceError`` with
one line saying what is wrong.
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from tracker.live.capture import SourceError, opencv_input, opencv_name, quiet_open
from tracker.live.stream import Reconnect, Stream, is_url

#: The paper's webcam mode.
CAMERA_SIZE, CAMERA_FPS = (640, 480), 30.0
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
#: A camera that returns no frame this many times in a row has stopped.
CAMERA_RETRIES = 5


@dataclass
class Source:
    """An opened source: iterate it for RGB frames; ``describe`` says what it is."""

    kind: str  # "camera", "stream", "video" or "folder"
    name: str
    size: tuple[int, int]  # (w, h) of the first frame
    fps: float
    _cap: cv2.VideoCapture | None = None
    _files: list[Path] | None = None
    _first: np.ndarray | None = None
    _stream: Stream | None = None
    fps_note: str = ""  # how the rate is known, when not from the source

    @property
    def live(self) -> bool:
        """A camera or a stream: frames come in real time, timed by the wall clock."""
        return self.kind in ("camera", "stream")

    @property
    def ended(self) -> str:
        """Why the frames stopped: ``source ended``, or what became of a stream."""
        return self._stream.ended if self._stream is not None else "source ended"

    def describe(self) -> str:
        w, h = self.size
        return f"{self.kind} {self.name}: {w}x{h} at {self.fps:g} fps{self.fps_note}"

    def frames(self) -> Iterator[np.ndarray]:
        """RGB frames until the source ends (a camera: until it stops delivering; a stream:
        until it cannot be reconnected)."""
        if self._stream is not None:
            for bgr in self._stream.frames():
                yield cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            return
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
        if self._stream is not None:
            self._stream.close()


def _read_image(path: Path) -> np.ndarray:
    bgr = cv2.imread(opencv_name(path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise SourceError(f"cannot read image {path}: not an image file, or corrupt")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def open_source(spec: str, reconnect: Reconnect | None = None,
                announce: Callable[[str], None] = print) -> Source:
    """Open ``0`` / ``/dev/video0`` (camera), ``http://...`` / ``rtsp://...`` (a network
    camera; ``reconnect`` says how it is reopened after a drop, ``announce`` gets a line per
    attempt), ``clip.mp4`` (video) or ``frames/`` (folder)."""
    if is_url(spec):
        stream = Stream(spec, reconnect, announce)
        return Source("stream", stream.name, stream.size, stream.fps, _stream=stream,
                      fps_note="" if stream.fps_given else " (assumed: the stream sends none)")
    if re.fullmatch(r"\d+", spec) or is_camera_device(spec):
        return _camera(int(spec) if spec.isdigit() else spec)
    path = Path(opencv_input(spec, folder=True))
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        for f in files:
            opencv_input(f)
        if not files:
            raise SourceError(f"folder {spec} holds no images ({', '.join(IMAGE_SUFFIXES)})")
        first = _read_image(files[0])
        return Source("folder", spec, (first.shape[1], first.shape[0]), CAMERA_FPS,
                      _files=files, _first=first)
    if not path.exists():
        raise SourceError(f"source {spec!r} does not exist: give a camera index (0), a device "
                          "(/dev/video0), a stream URL (http://..., rtsp://...), a video file "
                          "or a folder of images")
    cap, ok, bgr = quiet_open(str(path))
    if not ok:
        cap.release()
        raise SourceError(f"cannot read video {spec}: not a video OpenCV can decode, or corrupt")
    fps = cap.get(cv2.CAP_PROP_FPS) or CAMERA_FPS
    return Source("video", spec, (bgr.shape[1], bgr.shape[0]), float(fps), _cap=cap,
                  _first=cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))


def is_camera_device(spec: str) -> bool:
    """``/dev/videoN``, or a link to one (``/dev/v4l/by-id/...``): a V4L2 camera."""
    if spec.startswith("/dev/video"):
        return True
    try:
        real = os.path.realpath(spec)
        return re.fullmatch(r"/dev/video\d+", real) is not None \
            and stat.S_ISCHR(os.stat(real).st_mode)
    except (OSError, ValueError):
        return False


def check_source(spec: str) -> str:
    """``spec`` checked as a source without opening it: a URL, a camera, or a name OpenCV can
    take that is a video file, a folder or nothing yet (``SourceError`` otherwise)."""
    if not (is_url(spec) or re.fullmatch(r"\d+", spec) or is_camera_device(spec)):
        opencv_input(spec, folder=True)
    return spec


def _camera(index: int | str) -> Source:
    cap, ok, bgr = quiet_open(index)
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


__all__ = ["Source", "SourceError", "open_source", "check_source", "is_url", "Reconnect"]
