"""Real footage read into the simulator's frame: a video file or a folder of images, each frame
fitted to 640x480 (scaled to cover it with the aspect kept, then cropped about the centre), so
a clip from any camera shares one frame with the simulator's.

A file OpenCV cannot decode is one line naming it, never FFmpeg's own output.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from handsim.errors import ScenarioError
from handsim.io.opencv_paths import opencv_input
from handsim.world.camera import FRAME_H, FRAME_W

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp")
#: A frame folder plays at this rate [fps] (a webcam's).
FOLDER_FPS = 30.0


def fit_frame(rgb: np.ndarray) -> np.ndarray:
    """``rgb`` scaled to cover 640x480 (aspect kept) and cropped about its centre."""
    h, w = rgb.shape[:2]
    s = max(FRAME_W / w, FRAME_H / h)
    size = (max(FRAME_W, int(round(w * s))), max(FRAME_H, int(round(h * s))))
    if size != (w, h):
        rgb = cv2.resize(rgb, size, interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
    x0, y0 = (size[0] - FRAME_W) // 2, (size[1] - FRAME_H) // 2
    return np.ascontiguousarray(rgb[y0:y0 + FRAME_H, x0:x0 + FRAME_W])


def image_files(folder: Path) -> list[Path]:
    """The images of a frame folder, in name order (the order its frames play in)."""
    return sorted(f for f in Path(folder).iterdir() if f.suffix.lower() in IMAGE_SUFFIXES)


def read_plate(path: str, frames: tuple[int, int] | None = None
               ) -> tuple[list[np.ndarray], float]:
    """The plate's frames ``frames[0]``..``frames[1]`` (0-based, both included; all if None),
    fitted to 640x480, and its frame rate."""
    p = Path(opencv_input("plate", path, folder=True))
    first, last = frames if frames is not None else (0, None)
    if p.is_dir():
        files = image_files(p)
        chosen, fps = files[first:None if last is None else last + 1], FOLDER_FPS
        for f in chosen:
            opencv_input("plate image", f)
        out = [fit_frame(_image(f)) for f in chosen]
        count = len(files)
    elif p.is_file():
        out, fps, count = _video(p, first, last)
    else:
        raise ScenarioError(f"plate {path!r} does not exist: give a video file or a folder of "
                            "images (scene.plate, --plate)")
    if not out:
        what = f"{count} frames" if count else "no frames"
        raise ScenarioError(f"plate {path!r} has {what}" + (
            f", so plate_frames {list(frames)} selects none" if frames and count else
            ": record one (handtrack record-plate) or give another"))
    if last is not None and first + len(out) - 1 < last:
        raise ScenarioError(f"plate {path!r} has {count} frames, so plate_frames "
                            f"{list(frames)} runs past its end (last index {count - 1})")
    return out, fps


def _image(path: Path) -> np.ndarray:
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if bgr is None:
        raise ScenarioError(f"plate image {str(path)!r} cannot be read: not an image, or corrupt")
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


@contextlib.contextmanager
def _no_ffmpeg_output() -> Iterator[None]:
    """Silence file descriptor 2, where FFmpeg writes from C about a file it cannot decode:
    what is wrong with the plate is said once, in our own line."""
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _video(path: Path, first: int, last: int | None) -> tuple[list[np.ndarray], float, int]:
    with _no_ffmpeg_output():
        return _decode(path, first, last)


def _decode(path: Path, first: int, last: int | None) -> tuple[list[np.ndarray], float, int]:
    cap = cv2.VideoCapture(str(path))
    try:
        if not cap.isOpened():
            raise ScenarioError(f"plate {str(path)!r} is not a video OpenCV can read, nor a "
                                "folder of images")
        fps = cap.get(cv2.CAP_PROP_FPS) or FOLDER_FPS
        out, k = [], 0
        while last is None or k <= last:
            ok, bgr = cap.read()
            if not ok:
                break
            if k >= first:
                out.append(fit_frame(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)))
            k += 1
        if k == 0:
            raise ScenarioError(f"plate {str(path)!r} holds no frame OpenCV can decode")
        return out, float(fps), k
    finally:
        cap.release()
