"""The one tracker API: ``init(frame, box)`` then ``update(frame) -> TrackResult``.

Frames are RGB uint8 arrays (H, W, 3) of any size (fixed after ``init``); boxes are (x, y, w, h)
in pixels. Bad arguments raise ``ValueError`` naming the argument, the allowed range and the
value given.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TrackResult:
    """What a tracker reports for one frame.

    Attributes
    ----------
    centroid : (x, y) float, px. The hand estimate (the paper's "centroid of the detected hand").
    box : (x, y, w, h) float, px. The tracked region.
    points : (N, 2) float32, px. Features (flock trackers) or particles (MSEPF); (0, 2) if none.
    groups : (N,) int8. Sub-flock of each point (0, or 0/1 while HTFOA is split).
    lost : bool. The tracker has lost the target (it stays lost until ``init``).
    """

    centroid: tuple[float, float]
    box: tuple[float, float, float, float]
    points: np.ndarray
    groups: np.ndarray
    lost: bool


#: Smallest frame side [px] every tracker handles: KLT's sub-pixel refinement needs at least
#: twice its 5 px half-window plus 5 (cv2.cornerSubPix asserts otherwise).
MIN_FRAME_PX = 16


def check_frame(frame: object, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """The frame as an array, or ``ValueError`` if it is not RGB uint8 (of ``shape``)."""
    if not isinstance(frame, np.ndarray):
        raise ValueError(f"frame must be a numpy array (H, W, 3) uint8 RGB, got {type(frame)}")
    if frame.dtype != np.uint8:
        raise ValueError(f"frame must have dtype uint8, got {frame.dtype}")
    if frame.ndim != 3 or frame.shape[2] != 3 or min(frame.shape[:2]) < MIN_FRAME_PX:
        raise ValueError(f"frame must have shape (H, W, 3) with H, W >= {MIN_FRAME_PX}, "
                         f"got {frame.shape}")
    if shape is not None and frame.shape != shape:
        raise ValueError(f"frame size changed: init had {shape}, got {frame.shape}; "
                         "call init() again for a new size")
    return frame


def check_box(box: object, shape: tuple[int, ...]) -> tuple[float, float, float, float]:
    """(x, y, w, h) as floats, or ``ValueError`` if empty or not inside the frame."""
    try:
        x, y, w, h = (float(v) for v in box)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"box must be four numbers (x, y, w, h) in pixels, got {box!r}") from None
    H, W = shape[:2]
    if not all(math.isfinite(v) for v in (x, y, w, h)):
        raise ValueError(f"box must be finite, got {box!r}")
    if w < 4 or h < 4:
        raise ValueError(f"box width and height must be >= 4 px, got w={w:g}, h={h:g}")
    if x < 0 or y < 0 or x + w > W or y + h > H:
        raise ValueError(f"box must lie inside the {W}x{H} frame (0 <= x, x + w <= {W}, "
                         f"0 <= y, y + h <= {H}), got {box!r}")
    return x, y, w, h


class Tracker(ABC):
    """Base class: argument checks here, the algorithm in :meth:`_init` and :meth:`_update`."""

    name: str = ""

    def __init__(self) -> None:
        self._shape: tuple[int, ...] | None = None
        self._lost_result: TrackResult | None = None

    def init(self, frame: np.ndarray, box) -> TrackResult:
        """Start tracking the object in ``box`` (x, y, w, h) of ``frame``."""
        frame = check_frame(frame)
        b = check_box(box, frame.shape)
        self._shape = frame.shape
        self._lost_result = None
        return self._init(frame, b)

    def update(self, frame: np.ndarray) -> TrackResult:
        """Track into the next ``frame``."""
        if self._shape is None:
            raise ValueError("call init(frame, box) before update(frame)")
        frame = check_frame(frame, self._shape)
        if self._lost_result is not None:
            return self._lost_result
        result = self._update(frame)
        if result.lost:
            self._lost_result = result
        return result

    @abstractmethod
    def _init(self, frame: np.ndarray, box: tuple[float, float, float, float]) -> TrackResult:
        ...

    @abstractmethod
    def _update(self, frame: np.ndarray) -> TrackResult:
        ...


def box_around(centre: np.ndarray, w: float, h: float) -> tuple[float, float, float, float]:
    return float(centre[0] - w / 2), float(centre[1] - h / 2), float(w), float(h)
