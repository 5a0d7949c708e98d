"""The agreement of twins with real footage, as pure functions of per-clip pairs.

A *pair* is one tracker on one clip, run on the real frames and on the twin's, both scored alike
(against the hand's keypoint box, on the frames the real truth judges, from the same first
frame): a mapping with ``clip``, ``tracker``, ``frames`` (the clip's), and per side (``real_``,
``twin_``) ``tracked`` (frames until the first loss), ``lost_at`` (the first loss's frame, None
if never lost) and ``on_hand`` (the share of judged frames on the hand).

Two losses agree when both happen and lie within :func:`window` of each other. A metric with
nothing to count (no real loss to reproduce, fewer than two trackers to order) is None, never 0.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from handsim.eval.scoring import score

#: [frames] The least distance within which a twin's loss still matches the real one: the
#: issue's rule, max(15 frames, 10 % of the clip).
WINDOW_MIN_FRAMES = 15
WINDOW_SHARE = 0.10  # [share of the clip's frames]


def window(n_frames: int) -> float:
    """Frames within which two losses on a clip of ``n_frames`` frames agree."""
    return max(float(WINDOW_MIN_FRAMES), WINDOW_SHARE * n_frames)


def on_target(centroids: np.ndarray, lost: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(N,) bool: the tracker answered (not lost, a finite centroid) inside that frame's
    (x, y, w, h) box; False where the box is not finite."""
    c, b = np.asarray(centroids, float), np.asarray(boxes, float)
    with np.errstate(invalid="ignore"):
        inside = ((b[:, 0] <= c[:, 0]) & (c[:, 0] < b[:, 0] + b[:, 2])
                  & (b[:, 1] <= c[:, 1]) & (c[:, 1] < b[:, 1] + b[:, 3]))
    return score.answered(c, lost) & inside & np.isfinite(b).all(axis=1)


def run_metrics(hits: np.ndarray, judged: np.ndarray, start: int) -> dict:
    """``tracked``, ``lost_at`` and ``on_hand`` of one run: ``hits`` (N,) on target per frame,
    ``judged`` (N,) the frames that count; the start frame is on target and judged (the
    tracker starts from the true box)."""
    hits, judged = np.array(hits, bool), np.array(judged, bool)
    hits[start] = judged[start] = True
    seen = judged[start:]
    return {"tracked": score.tracking_length(hits, start, judged),
            "lost_at": score.first_loss(hits, judged, start),
            "on_hand": round(float(np.mean(hits[start:][seen])), 6)}


def agree(a: int | None, b: int | None, n_frames: int) -> bool:
    """Both runs lost the hand, at frames within :func:`window` of each other."""
    return a is not None and b is not None and abs(a - b) <= window(n_frames)


def _share(hits: int, of: int) -> float | None:
    return hits / of if of else None


def reproduced(pairs: Iterable[Mapping]) -> float | None:
    """Of the real losses, the share the twin also shows within the window of the real frame."""
    real = [p for p in pairs if p["real_lost_at"] is not None]
    return _share(sum(agree(p["real_lost_at"], p["twin_lost_at"], p["frames"]) for p in real),
                  len(real))


def spurious(pairs: Iterable[Mapping]) -> float | None:
    """Of the twin's losses, the share real footage does not show (the real run kept the hand,
    or lost it farther than the window away)."""
    twin = [p for p in pairs if p["twin_lost_at"] is not None]
    return _share(sum(not agree(p["real_lost_at"], p["twin_lost_at"], p["frames"])
                      for p in twin), len(twin))


def totals(pairs: Iterable[Mapping], side: str) -> dict[str, int]:
    """Per tracker (in the order met), frames until the first loss summed over its clips on
    ``side`` (``real`` or ``twin``)."""
    out: dict[str, int] = {}
    for p in pairs:
        out[p["tracker"]] = out.get(p["tracker"], 0) + p[f"{side}_tracked"]
    return out


def tie_frames(pairs: Iterable[Mapping]) -> float:
    """How close two trackers' totals are to count as tied: the window of all the clips taken
    as one, max(15, 10 % of their frames); a total sums one length per clip, so its
    uncertainty is the whole set's, not one clip's."""
    frames = {p["clip"]: p["frames"] for p in pairs}
    return window(sum(frames.values()))


def _sign(d: float, tie: float) -> int:
    return 0 if abs(d) <= tie else (1 if d > 0 else -1)


def tau_b(real: Sequence[float], twin: Sequence[float], tie: float = 0.0) -> float | None:
    """Kendall's tau-b between two scorings of the same items, two values within ``tie`` of
    each other counting as tied; None with fewer than two items with finite values on both
    sides, or when either side ties everything (the order is undefined)."""
    keep = [(a, b) for a, b in zip(real, twin, strict=True)
            if math.isfinite(a) and math.isfinite(b)]
    n = len(keep)
    concordant = discordant = tied_real = tied_twin = 0
    for i in range(n):
        for j in range(i + 1, n):
            sr = _sign(keep[i][0] - keep[j][0], tie)
            st = _sign(keep[i][1] - keep[j][1], tie)
            tied_real += sr == 0
            tied_twin += st == 0
            concordant += sr * st > 0
            discordant += sr * st < 0
    pairs = n * (n - 1) // 2
    denominator = math.sqrt((pairs - tied_real) * (pairs - tied_twin))
    return (concordant - discordant) / denominator if denominator > 0 else None


def replay_errors(twin_centroids: np.ndarray, truth_centroids: np.ndarray,
                  truth_boxes: np.ndarray, judged: np.ndarray) -> np.ndarray:
    """Per judged frame, the twin's hand centroid's distance from the real truth's centroid in
    real hand widths (the truth box's width); frames where either is not finite are left out."""
    d = np.asarray(twin_centroids, float) - np.asarray(truth_centroids, float)
    width = np.asarray(truth_boxes, float)[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        e = np.hypot(d[:, 0], d[:, 1]) / width
    e = e[np.asarray(judged, bool)]
    return e[np.isfinite(e)]


def median(values: Sequence[float] | np.ndarray) -> float | None:
    """The median of the finite ``values``, None where there are none."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return float(np.median(v)) if len(v) else None


def summary(pairs: Sequence[Mapping], errors: Sequence[float] | np.ndarray) -> dict:
    """The totals of a run: reproduced, spurious, tau (with its tie) and the median replay
    error (of ``errors``, every judged frame of every clip), with the counts behind them."""
    real, twin = totals(pairs, "real"), totals(pairs, "twin")
    tie = tie_frames(pairs) if pairs else None
    names = list(real)
    tau = tau_b([real[t] for t in names], [twin[t] for t in names], tie) if pairs else None
    real_lost = [p for p in pairs if p["real_lost_at"] is not None]
    twin_lost = [p for p in pairs if p["twin_lost_at"] is not None]
    return {"reproduced": reproduced(pairs), "spurious": spurious(pairs), "tau": tau,
            "replay_error_hw": median(errors),
            "real_losses": len(real_lost),
            "reproduced_losses": sum(agree(p["real_lost_at"], p["twin_lost_at"], p["frames"])
                                     for p in real_lost),
            "twin_losses": len(twin_lost),
            "spurious_losses": sum(not agree(p["real_lost_at"], p["twin_lost_at"], p["frames"])
                                   for p in twin_lost),
            "tie_frames": tie, "totals": {"real": real, "twin": twin}}
