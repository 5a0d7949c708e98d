"""A real clip read into the simulator's frame: its frames fitted to 640x480, its truth and hand
landmarks mapped through the same fit, so the real clip and its twin share one frame.

A frame is fitted as :func:`handsim.io.video.fit_frame` fits it: scaled to cover 640x480 with
the aspect kept, then cropped about the centre. A point (x, y) of the source therefore lands at
(x * sx - x0, y * sy - y0) (:func:`fit_transform`), with the scales of the rounded resized size.

Landmark files are read by :mod:`handsim.eval.formats.landmarks_csv`:
``NAME.landmarks.csv`` (one hand, a ``frame`` column), ``NAME.hands.csv`` (two hands, a ``hand``
identity column: the identity whose landmarks' bounds match the truth box is the clip's hand),
or ``landmarks.csv`` inside a frame folder (a ``file`` column naming each image).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.formats.landmarks_csv import clip_landmarks
from handsim.eval.formats.truth_csv import read_truth
from handsim.io.video import fit_frame, image_files
from handsim.world.camera import FRAME_H, FRAME_W


@dataclass(frozen=True)
class RealClip:
    """A real clip in the simulator's frame.

    ``frames``: every frame fitted to 640x480 RGB uint8; ``centroid`` (N, 2), ``box`` (N, 4)
    x, y, w, h [px] and ``visible`` (N,) the truth mapped through the same fit (NaN and 0 where
    the truth has no hand; ``visible`` also scaled by the share of the box inside the fitted
    frame); ``landmarks`` (N, 21, 2) [px] mapped likewise, NaN where none was found, or None;
    ``other`` the user's other hand's landmarks likewise, from a two-hand file (else None).
    """

    name: str
    source: str
    fps: float
    frames: tuple[np.ndarray, ...]
    centroid: np.ndarray
    box: np.ndarray
    visible: np.ndarray
    landmarks: np.ndarray | None
    other: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.frames)


def fit_transform(width: int, height: int) -> tuple[float, float, float, float]:
    """(sx, sy, x0, y0): a source frame of ``width`` x ``height`` fitted to 640x480 as
    :func:`~handsim.io.video.fit_frame` does maps (x, y) to (x * sx - x0, y * sy - y0)."""
    s = max(FRAME_W / width, FRAME_H / height)
    w, h = max(FRAME_W, int(round(width * s))), max(FRAME_H, int(round(height * s)))
    return w / width, h / height, float((w - FRAME_W) // 2), float((h - FRAME_H) // 2)


def map_points(points: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(..., 2) points [px of a ``size`` = (w, h) source] in the fitted frame; NaN stays NaN."""
    sx, sy, x0, y0 = fit_transform(*size)
    p = np.asarray(points, np.float64)
    return np.stack([p[..., 0] * sx - x0, p[..., 1] * sy - y0], -1)


def map_boxes(boxes: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(N, 4) boxes x, y, w, h [px of a ``size`` source] in the fitted frame."""
    sx, sy, _, _ = fit_transform(*size)
    b = np.asarray(boxes, np.float64)
    return np.concatenate([map_points(b[:, :2], size), b[:, 2:] * (sx, sy)], 1)


def share_inside(boxes: np.ndarray) -> np.ndarray:
    """(N,) share of each box's area inside the 640x480 frame (0 for a NaN box)."""
    b = np.nan_to_num(np.asarray(boxes, np.float64))
    x1, y1 = b[:, 0] + b[:, 2], b[:, 1] + b[:, 3]
    w = np.clip(np.minimum(x1, FRAME_W) - np.maximum(b[:, 0], 0), 0, None)
    h = np.clip(np.minimum(y1, FRAME_H) - np.maximum(b[:, 1], 0), 0, None)
    area = b[:, 2] * b[:, 3]
    whole = (b[:, 0] >= 0) & (b[:, 1] >= 0) & (x1 <= FRAME_W) & (y1 <= FRAME_H)
    share = np.minimum(w * h / np.where(area > 0, area, 1.0), 1.0)
    return np.where(area > 0, np.where(whole, 1.0, share), 0.0)


def read_clip(source: str, truth_path: Path, landmarks_path: Path | None = None) -> RealClip:
    """Read a video file or a frame folder with its truth (and landmarks) into a
    :class:`RealClip`; a clip that cannot be read or a truth (or landmark file) that does not
    match it is one line (:class:`~handsim.errors.HandsimError`)."""
    frames, size, fps, names = _frames(source)
    truth = read_truth(Path(truth_path))
    if len(truth) != len(frames):
        raise HandsimError(f"truth file {truth_path} has {len(truth)} rows but {source} has "
                           f"{len(frames)} frames: give the truth made for this clip")
    box = map_boxes(truth.box, size)
    landmarks = other = None
    if landmarks_path is not None:
        raw, raw_other = clip_landmarks(Path(landmarks_path), len(frames), names, truth.box)
        landmarks = map_points(raw, size)
        other = None if raw_other is None else map_points(raw_other, size)
    src = Path(source)
    name = src.name if src.is_dir() else src.stem
    return RealClip(name, str(source), fps, tuple(frames), map_points(truth.centroid, size), box,
                    truth.visible * share_inside(box), landmarks, other)


def _frames(source: str) -> tuple[list[np.ndarray], tuple[int, int], float, list[str]]:
    """(fitted frames, source (w, h), fps, image names of a folder or []) of ``source``."""
    from tracker.live.sources import SourceError, open_source

    path = Path(source)
    if not (path.is_file() or path.is_dir()):
        raise HandsimError(f"clip {source} does not exist: give a video file or a folder of "
                           "images")
    try:
        src = open_source(str(path), announce=lambda _: None)
    except SourceError as exc:
        raise HandsimError(str(exc)) from None
    try:
        frames = [fit_frame(f) for f in src.frames()]
    except SourceError as exc:
        raise HandsimError(str(exc)) from None
    finally:
        src.close()
    names = [p.name for p in image_files(path)] if path.is_dir() else []
    return frames, src.size, src.fps, names
