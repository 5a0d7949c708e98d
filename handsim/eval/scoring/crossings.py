"""Crossings of the two hands: does a tracker stay on the target when the other hand passes?

The other hand is the distractor most like the target, and trackers go to it as the hands
cross. A *crossing* starts at the frame where the two hands' boxes begin to overlap after not
overlapping; the tracker *holds* it when it is on the target :data:`CROSSING_LAG` frames later.

- Boxes overlap when their intersection has a positive area (boxes that share an edge only do
  not). A frame where either hand is not seen (a zero box: out of view, or hidden behind the
  other hand) keeps the state of the frame before, so a hand passing wholly behind the other is
  one crossing, not two; before either is first seen the hands count as apart. The first frame
  is no onset (no frame before it was apart).
- A crossing is *judged* at the first frame at or after ``onset + CROSSING_LAG`` where the
  target is seen (a target hidden behind the other hand then is judged when it comes out);
  one whose clip ends first is not judged.
- A crossing counts for a tracker when it is judged and the tracker *met* it on the target (on
  the target at the onset): a tracker lost before the crossing has not lost it there. The share
  is held over counted crossings, None when none counts.

Pure functions of per-frame arrays, so a recorded clip is scored the same way as the bench.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Frames after a crossing's onset at which the tracker must still be on the target (the
#: issue's "10 frames later": a third of a second at 30 fps, about a crossing's length).
CROSSING_LAG = 10


@dataclass(frozen=True)
class Crossing:
    """One crossing as one tracker went through it (frames index the clip)."""

    onset: int  #: first frame of the overlap
    met: bool  #: the tracker on the target at the onset
    judged_at: int | None  #: the frame it is judged at; None when the clip ends first
    held: bool | None  #: on the target at ``judged_at``; None when not judged


def _boxes(b) -> np.ndarray:
    return np.asarray(b, np.int64).reshape(-1, 4)


def seen(boxes) -> np.ndarray:
    """(N,) bool: frames whose (x, y, w, h) box is not empty."""
    b = _boxes(boxes)
    return (b[:, 2] > 0) & (b[:, 3] > 0)


def overlapping(a, b) -> np.ndarray:
    """(N,) bool: frames where boxes ``a`` and ``b`` (each (N, 4) x, y, w, h) share a positive
    area; False where either is empty."""
    a, b = _boxes(a), _boxes(b)
    w = np.minimum(a[:, 0] + a[:, 2], b[:, 0] + b[:, 2]) - np.maximum(a[:, 0], b[:, 0])
    h = np.minimum(a[:, 1] + a[:, 3], b[:, 1] + b[:, 3]) - np.maximum(a[:, 1], b[:, 1])
    return seen(a) & seen(b) & (w > 0) & (h > 0)


def onsets(target, other) -> np.ndarray:
    """Frames where the target's and the other hand's boxes begin to overlap after not
    overlapping; a frame where either hand is not seen keeps the frame before's state."""
    over = overlapping(target, other)
    both = seen(target) & seen(other)
    # Each frame's last frame with both hands seen (-1: none yet), whose state it keeps.
    last = np.maximum.accumulate(np.where(both, np.arange(len(over)), -1))
    state = np.where(last >= 0, over[np.maximum(last, 0)], False)
    return np.flatnonzero(state[1:] & ~state[:-1]) + 1


def crossings(target, other, on_target, lag: int = CROSSING_LAG) -> list[Crossing]:
    """Each crossing of the clip, and how the tracker whose per-frame answer is on the target
    where ``on_target`` (N,) bool went through it."""
    on = np.asarray(on_target, bool)
    visible = seen(target)
    out = []
    for k in onsets(target, other):
        later = np.flatnonzero(visible[k + lag:])
        at = int(later[0]) + int(k) + lag if len(later) else None
        out.append(Crossing(int(k), bool(on[k]), at, None if at is None else bool(on[at])))
    return out


def summary(found: list[Crossing]) -> dict:
    """``crossings`` judged, ``met`` on the target, ``held`` of those, and ``share``
    (held / met; None when the tracker met none)."""
    counted = [c for c in found if c.judged_at is not None and c.met]
    held = sum(bool(c.held) for c in counted)
    return {"crossings": sum(c.judged_at is not None for c in found), "met": len(counted),
            "held": held, "share": held / len(counted) if counted else None}
