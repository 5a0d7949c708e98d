"""Scoring a tracker on an annotated clip (a video or a folder of frames), as the bench does.

The tracker starts from the true box of the first fully visible frame. With the hand masks
that ``handtrack render --masks`` writes, "on the hand" is the bench's mask test, so a rendered
clip scores exactly as the bench scored its sequence; with boxes only (real, hand-annotated
clips) it is the centroid falling inside the true box.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError
from handsim.eval import score
from handsim.eval.masks import load_masks
from handsim.eval.truthfile import read_truth


def score_clip(video: str, truth_path: Path, tracker_name: str = "htfoa",
               masks_path: Path | None = None, params: dict | None = None) -> dict:
    """The bench's metrics for one tracker on one annotated clip."""
    import tracker
    from tracker.live.sources import SourceError, open_source

    truth = read_truth(truth_path)
    masks = load_masks(masks_path) if masks_path is not None else None
    try:
        t = tracker.make(tracker_name, **(params or {}))
        src = open_source(video)
    except (SourceError, ValueError) as exc:
        raise HandsimError(str(exc)) from None
    start = score.start_frame(truth.visible)
    if start is None:
        raise HandsimError(f"{truth_path}: the target is never fully visible")
    n = 0
    centroids, lost, on = [], [], []
    spent = 0.0
    try:
        for k, frame in enumerate(src.frames()):
            if k >= len(truth):
                raise HandsimError(f"{truth_path} has {len(truth)} rows, fewer than the "
                                   f"frames of {video} (frame {k} has none)")
            n = k + 1
            if k < start:
                centroids.append((np.nan, np.nan))
                lost.append(False)
                on.append(False)
                continue
            if k == start:
                r = t.init(frame, tuple(int(v) for v in truth.box[k]))
                c = truth.centroid[k]
            else:
                c0 = time.perf_counter()
                r = t.update(frame)
                spent += time.perf_counter() - c0
                c = np.array(r.centroid)
            centroids.append(tuple(c))
            lost.append(bool(r.lost) and k > start)
            on.append(k == start or _on_target(c, k, truth, masks))
    finally:
        src.close()
    if masks is not None and len(masks) < n:
        raise HandsimError(f"{masks_path} has {len(masks)} masks, fewer than the {n} frames")
    c = np.array(centroids, float)
    speed = np.r_[0.0, np.hypot(*np.diff(truth.centroid[:n], axis=0).T)]
    run = score.score_run(start=start, centroids=c, on_hand=np.array(on), lost=np.array(lost),
                          truth_centroids=truth.centroid[:n], visible=truth.visible[:n],
                          over_face=np.zeros(n, bool), speed=np.nan_to_num(speed),
                          posture=["unknown"] * n, light=np.ones(n), seconds=spent)
    return {"sequence": str(video), "tracker": tracker_name, **run}


def _on_target(c: np.ndarray, k: int, truth, masks) -> bool:
    if not np.all(np.isfinite(c)):
        return False
    if masks is not None:
        return masks.contains(k, int(np.floor(c[0])), int(np.floor(c[1])))
    x, y, w, h = truth.box[k]
    return bool(np.isfinite(x) and x <= c[0] < x + w and y <= c[1] < y + h)
