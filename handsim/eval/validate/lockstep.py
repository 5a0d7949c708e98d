"""Every tracker on one stream of frames in lockstep: each frame read (or rendered) once and shown
to all trackers in turn, as the bench does (:mod:`handsim.eval.scoring.sequence`).

The stream yields (frame, target box) per frame; each tracker starts from the target box of the
start frame, clipped to the frame. A user's tracker is shown its own read-only copy of each
frame and its failure is one line naming it; a built-in tracker's failure is a bug and raises.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.scoring.sequence import failure, is_user
from tracker.api import MIN_BOX_PX, check_result, private_frame


@dataclass(frozen=True)
class Track:
    """One tracker's answers: (N, 2) centroids [px] (NaN before the start), (N,) declared
    lost, and the seconds its updates took."""

    centroids: np.ndarray
    lost: np.ndarray
    seconds: float


def start_box(box: np.ndarray, size: tuple[int, int], where: str) -> tuple[int, int, int, int]:
    """``box`` (x, y, w, h) [px] clipped to a (width, height) frame as whole pixels, at least
    ``MIN_BOX_PX`` on each side; ``where`` names the clip and frame in the error."""
    w, h = size
    x0, y0 = max(float(box[0]), 0.0), max(float(box[1]), 0.0)
    x1, y1 = min(float(box[0] + box[2]), float(w)), min(float(box[1] + box[3]), float(h))
    if not np.isfinite([x0, y0, x1, y1]).all() or x1 - x0 < MIN_BOX_PX or y1 - y0 < MIN_BOX_PX:
        raise HandsimError(f"{where}: the start box {np.round(box, 1).tolist()} covers less than "
                           f"{MIN_BOX_PX}x{MIN_BOX_PX} px of the {w}x{h} frame; nothing to start "
                           "a tracker from")
    xi, yi = int(np.floor(x0)), int(np.floor(y0))
    return xi, yi, int(np.floor(x1)) - xi, int(np.floor(y1)) - yi


def _call(name: str, where: str, call, *args):
    try:
        return check_result(name, call(*args))
    except Exception as exc:
        if not is_user(name):
            raise
        raise HandsimError(f"{where}: {failure(name, exc)}") from None


def run(stream: Iterable[tuple[np.ndarray, np.ndarray]], start: int, names: Sequence[str],
        params: Mapping[str, dict] | None, where: str,
        step: Callable[[], None] | None = None) -> tuple[dict[str, Track], np.ndarray]:
    """Each tracker of ``names`` (made with ``params``) on ``stream``, started at frame
    ``start``; its tracks and the (N, 4) target boxes the stream gave. ``step`` is called once
    a frame (a progress bar); ``where`` names the stream in errors."""
    import tracker

    made = {}
    for name in names:
        try:
            made[name] = tracker.make(name, **(params or {}).get(name, {}))
        except ValueError as exc:
            raise HandsimError(f"{where}: {exc}") from None
    private = {name for name in names if is_user(name)}
    cents: dict[str, list] = {name: [] for name in names}
    lost: dict[str, list[bool]] = {name: [] for name in names}
    spent = dict.fromkeys(names, 0.0)
    boxes = []
    for k, (frame, box) in enumerate(stream):
        boxes.append(np.asarray(box, float))
        for name, t in made.items():
            shown = private_frame(frame) if name in private else frame
            if k < start:
                c, gone = (np.nan, np.nan), False
            elif k == start:
                size = (frame.shape[1], frame.shape[0])
                _call(name, where, t.init, shown, start_box(box, size, f"{where} frame {k}"))
                c, gone = tuple(np.asarray(box[:2], float) + np.asarray(box[2:], float) / 2), False
            else:
                t0 = time.perf_counter()
                r = _call(name, where, t.update, shown)
                spent[name] += time.perf_counter() - t0
                c, gone = r.centroid, bool(r.lost)
            cents[name].append(c)
            lost[name].append(gone)
        if step is not None:
            step()
    tracks = {name: Track(np.array(cents[name], float).reshape(-1, 2),
                          np.array(lost[name], bool), spent[name]) for name in names}
    return tracks, np.array(boxes, float).reshape(-1, 4)
