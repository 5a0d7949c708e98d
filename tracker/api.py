"""The one tracker API: ``init(frame, box)`` then ``update(frame) -> TrackResult``.

Frames are RGB uint8 arrays (H, W, 3) of any size (fixed after ``init``; 640x480 in the
simulator); boxes are (x, y, w, h) in pixels. Bad arguments raise ``ValueError`` naming the
argument, the allowed range and the value given.

Any object with these two methods is a tracker (:class:`TrackerProtocol`); ``update`` (and
``init``) may return a :class:`TrackResult`, a plain ``(x, y)`` centre or ``(x, y, w, h)`` box,
or ``None`` for "lost". :class:`Wrapped` turns such an object into a :class:`Tracker`.
"""

from __future__ import annotations

import math
import numbers
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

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
    lost : bool. The tracker has lost the target. For most trackers it stays lost until
        ``init``; one that ``recovers`` (the guided flock) reports it per frame: true while the
        hand is not found, false again once it has found it.
    """

    centroid: tuple[float, float]
    box: tuple[float, float, float, float]
    points: np.ndarray
    groups: np.ndarray
    lost: bool


#: Smallest frame side [px] every tracker handles: KLT's sub-pixel refinement needs at least
#: twice its 5 px half-window plus 5 (cv2.cornerSubPix asserts otherwise).
MIN_FRAME_PX = 16
#: Smallest start box side [px]: fewer pixels hold no corners to track.
MIN_BOX_PX = 4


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
    if w < MIN_BOX_PX or h < MIN_BOX_PX:
        raise ValueError(f"box width and height must be >= {MIN_BOX_PX} px, got w={w:g}, "
                         f"h={h:g}")
    if x < 0 or y < 0 or x + w > W or y + h > H:
        raise ValueError(f"box must lie inside the {W}x{H} frame (0 <= x, x + w <= {W}, "
                         f"0 <= y, y + h <= {H}), got {box!r}")
    return x, y, w, h


class Tracker(ABC):
    """Base class: argument checks here, the algorithm in :meth:`_init` and :meth:`_update`."""

    name: str = ""
    #: False: once lost, ``update`` returns the lost result until ``init`` (the paper's
    #: trackers). True: ``update`` goes on after a loss and ``lost`` is per frame.
    recovers: bool = False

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
        if result.lost and not self.recovers:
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


@runtime_checkable
class TrackerProtocol(Protocol):
    """What the bench needs of a tracker: start on a box, then follow frame by frame."""

    def init(self, frame: np.ndarray, box: tuple[float, float, float, float]) -> Any:
        """Start on ``box`` (x, y, w, h) [px] of ``frame`` (H, W, 3) uint8 RGB."""

    def update(self, frame: np.ndarray) -> Any:
        """The estimate in the next frame: TrackResult, (x, y), (x, y, w, h) or None (lost)."""


class ProtocolError(ValueError):
    """A user's tracker that does not follow :class:`TrackerProtocol` (or returned nonsense)."""


def _numbers(value: Any, n: int) -> bool:
    """``value`` is a sequence of ``n`` real numbers (not booleans)."""
    try:
        items = list(value)
    except TypeError:
        return False
    return len(items) == n and all(isinstance(v, numbers.Real) and not isinstance(v, bool)
                                   for v in items)


def _problem(r: TrackResult) -> str | None:
    """What is wrong with ``r`` as :class:`TrackResult` says it must be, or None."""
    if not isinstance(r.lost, (bool, np.bool_)):
        return f"lost must be True or False, got {r.lost!r}"
    if not _numbers(r.centroid, 2):
        return f"centroid must be two numbers (x, y) in pixels, got {r.centroid!r}"
    if not _numbers(r.box, 4):
        return f"box must be four numbers (x, y, w, h) in pixels, got {r.box!r}"
    if not r.lost and not all(math.isfinite(v) for v in (*r.centroid, *r.box)):
        return (f"centroid {tuple(r.centroid)!r} and box {tuple(r.box)!r} must be finite unless "
                "lost is True")
    points, groups = r.points, r.groups
    if not isinstance(points, np.ndarray) or points.ndim != 2 or points.shape[1] != 2 \
            or not np.issubdtype(points.dtype, np.number):
        return f"points must be a numeric array of shape (N, 2), got {_described(points)}"
    if not isinstance(groups, np.ndarray) or groups.shape != (len(points),) \
            or not np.issubdtype(groups.dtype, np.integer):
        return f"groups must be an integer array of shape ({len(points)},), one per point, " \
            f"got {_described(groups)}"
    return None


def _described(value: Any) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    return repr(value)


def check_result(name: str, result: Any) -> TrackResult:
    """``result`` if it is a :class:`TrackResult` with the fields it promises, or a
    :class:`ProtocolError` "tracker NAME: ..." saying which field is wrong.

    Checked where a tracker's answer is taken (the bench, ``score``, ``track``), so that a bad
    answer is refused there, naming the tracker, not later where it is used.
    """
    if not isinstance(result, TrackResult):
        raise ProtocolError(f"tracker {name}: must return a TrackResult, got {result!r}")
    problem = _problem(result)
    if problem is not None:
        raise ProtocolError(f"tracker {name}: its TrackResult is not valid: {problem}")
    return result


def as_result(value: Any, name: str, size: tuple[float, float] = (0.0, 0.0)) -> TrackResult:
    """A user tracker's return value as a :class:`TrackResult` (checked: :func:`check_result`).

    ``(x, y)`` is a centre (its box is ``size`` around it); ``(x, y, w, h)`` a box whose centre
    is the estimate; ``None`` or a non-finite estimate means the target is lost.
    """
    if isinstance(value, TrackResult):
        return check_result(name, value)
    empty = (np.zeros((0, 2), np.float32), np.zeros(0, np.int8))
    if value is None:
        return TrackResult((math.nan, math.nan), (math.nan,) * 4, *empty, True)
    try:
        v = [float(x) for x in np.asarray(value, dtype=np.float64).reshape(-1)]
    except (TypeError, ValueError):
        v = []
    if len(v) == 2:
        centre, box = (v[0], v[1]), (v[0] - size[0] / 2, v[1] - size[1] / 2, *size)
    elif len(v) == 4:
        centre, box = (v[0] + v[2] / 2, v[1] + v[3] / 2), tuple(v)
    else:
        raise ProtocolError(f"tracker {name}: update() must return a TrackResult, (x, y), "
                            f"(x, y, w, h) or None, got {value!r}")
    lost = not all(math.isfinite(c) for c in centre)
    return TrackResult(centre, box, *empty, lost)


class Wrapped(Tracker):
    """A :class:`TrackerProtocol` object behind the :class:`Tracker` checks and results."""

    def __init__(self, inner: Any, name: str) -> None:
        super().__init__()
        for method in ("init", "update"):
            if not callable(getattr(inner, method, None)):
                raise ProtocolError(f"tracker {name}: {type(inner).__name__} has no {method}() "
                                    "method; a tracker needs init(frame, box) and update(frame)")
        self.inner, self.name = inner, name
        self._size = (0.0, 0.0)

    def _init(self, frame: np.ndarray, box: tuple[float, float, float, float]) -> TrackResult:
        self._size = (box[2], box[3])
        got = self.inner.init(private_frame(frame), box)
        if got is None or isinstance(got, bool):  # many trackers return nothing, or success
            x, y, w, h = box
            return as_result((x, y, w, h), self.name)
        return as_result(got, self.name, self._size)

    def _update(self, frame: np.ndarray) -> TrackResult:
        return as_result(self.inner.update(private_frame(frame)), self.name, self._size)


def private_frame(frame: np.ndarray) -> np.ndarray:
    """A read-only copy of ``frame`` for a user's tracker: the bench shows one frame to every
    tracker, and a tracker that makes its frame writeable again (``setflags(write=True)``)
    and draws in it must change its own copy only, never what the others see."""
    own = frame.copy()
    own.flags.writeable = False
    return own
