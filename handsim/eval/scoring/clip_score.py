"""Scoring a tracker on an annotated clip (a video or a folder of frames), as the bench does.

The tracker starts from the true box of the first fully visible frame. With the hand masks
that ``handtrack render --masks`` writes, "on the hand" is the bench's test (hull or mask), so
a rendered clip scores exactly as the bench scored its sequence; with boxes only (real,
hand-annotated clips) it is the centroid falling inside the true box. With both hands'
landmarks beside the truth (``NAME.hands.csv``, as the real two-hand clips and
``handtrack render`` have them), the crossings of the two hands are counted as the bench counts
them: the target's box is the truth's, the other hand's its landmarks' bounds.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.formats import result_files
from handsim.eval.formats.hands_csv import hands_path
from handsim.eval.formats.landmarks_csv import clip_landmarks, keypoint_box
from handsim.eval.formats.masks import check_masks_match, load_masks
from handsim.eval.formats.truth_csv import read_truth
from handsim.eval.scoring import overlap, resets, score
from handsim.eval.scoring.replay import Replay
from handsim.eval.scoring.sequence import failure, is_user, second_failure
from handsim.io.video import image_files
from tracker.api import MIN_BOX_PX, ProtocolError, check_result
from tracker.registry import DEFAULT


def score_clip(video: str, truth_path: Path, tracker_name: str = DEFAULT,
               masks_path: Path | None = None, params: dict | None = None,
               criterion: str = "hull", results: Path | None = None) -> dict:
    """The bench's metrics for one tracker on one annotated clip.

    With masks, ``criterion`` is the bench's (``hull`` or ``mask``); with boxes only, on the
    hand means inside the true box (``criterion`` is reported as ``box``). With ``results``
    (a result file, :mod:`~handsim.eval.formats.result_files`, one line per frame from the
    start; its times beside it as ``NAME_time.txt``), the file's answers are scored, under the
    file's name, instead of a tracker's; it has no VOT figures, which need the tracker run.

    The truth must have one row per frame of the clip, and masks (if given) one mask of the
    frame's size per frame; the start box is clipped to the frame. Anything else is a
    :class:`HandsimError` naming the file.
    """
    import tracker
    from tracker.api import MIN_FRAME_PX
    from tracker.live.sources import SourceError, open_source

    truth = read_truth(truth_path)
    masks = load_masks(masks_path) if masks_path is not None else None
    boxes = hand_boxes(video, truth_path, truth)
    if results is not None:
        tracker_name = results.stem
    try:
        t = tracker.make(tracker_name, **(params or {})) if results is None else \
            Replay(_result_files(results), tracker_name)
        src = open_source(video)
    except (SourceError, ValueError) as exc:
        raise HandsimError(str(exc)) from None
    try:
        w, h = src.size
        if min(w, h) < MIN_FRAME_PX:
            raise HandsimError(f"{video} is {w}x{h}: trackers need frames of at least "
                               f"{MIN_FRAME_PX}x{MIN_FRAME_PX} px")
        if masks is not None and masks.shape[1:] != (h, w):
            raise HandsimError(f"{masks_path} holds {masks.shape[2]}x{masks.shape[1]} masks, "
                               f"the frames of {video} are {w}x{h}")
        if masks is not None:
            check_masks_match(masks, truth.box, str(masks_path), str(truth_path))
        start = score.start_frame(truth.visible)
        if start is None:
            raise HandsimError(f"{truth_path}: the target is never fully visible (no row with "
                               "visible 1 and a box), so there is nowhere to start")
        box = _start_box(truth.box[start], w, h, truth_path, start)
        if criterion not in ("hull", "mask"):
            raise HandsimError(f"criterion must be hull or mask, got {criterion!r}")
        if results is not None:
            t.load(len(truth) - start)
        again = None if results is not None else \
            (lambda: tracker.make(tracker_name, **(params or {})))
        run, n = _run(src, (tracker_name, t), truth, masks, start, box, video, truth_path,
                      masks_path, criterion, boxes, again)
    except HandsimError:
        raise
    except ProtocolError as exc:  # a bad answer: its line names the tracker
        if not is_user(tracker_name):
            raise
        raise HandsimError(str(exc)) from None
    except ValueError as exc:  # a tracker refusing the clip's frames (too small, not RGB)
        raise HandsimError(failure(tracker_name, exc) if is_user(tracker_name)
                           else f"{video}: tracker {tracker_name}: {exc}") from None
    except Exception as exc:
        if not is_user(tracker_name):
            raise
        raise HandsimError(failure(tracker_name, exc)) from None
    finally:
        src.close()
    if n != len(truth):
        raise HandsimError(f"{truth_path} has {len(truth)} rows but {video} has {n} frames; "
                           "the truth needs one row per frame")
    return {"sequence": str(video), "tracker": tracker_name,
            "criterion": criterion if masks is not None else "box", **run}


def _start_box(box: np.ndarray, w: int, h: int, truth_path: Path, k: int) -> tuple[int, ...]:
    """The first true box clipped to the frame, at least ``MIN_BOX_PX`` on each side."""
    x0, y0 = max(box[0], 0.0), max(box[1], 0.0)
    x1, y1 = min(box[0] + box[2], float(w)), min(box[1] + box[3], float(h))
    if x1 - x0 < MIN_BOX_PX or y1 - y0 < MIN_BOX_PX:
        raise HandsimError(f"{truth_path} frame {k}: the start box {np.round(box, 2).tolist()} "
                           f"covers less than {MIN_BOX_PX}x{MIN_BOX_PX} px of the {w}x{h} frame; "
                           "fix that row")
    xi, yi = int(np.floor(x0)), int(np.floor(y0))
    return xi, yi, int(np.floor(x1)) - xi, int(np.floor(y1)) - yi


def _result_files(results: Path) -> result_files.Files:
    """A clip's result file and, beside it as ``NAME_time.txt``, its times (no VOT run)."""
    times = results.with_name(f"{results.stem}_time.txt")
    return result_files.Files(results, times if times.is_file() else None, None)


def _restart_box(truth, k: int, size: tuple[int, int]) -> tuple[int, ...] | None:
    """The box a re-initialisation at frame ``k`` starts from: the true box clipped to the
    frame, where the target is fully visible and large enough; else None."""
    if not score.fully_visible(truth.visible[k]) or not np.isfinite(truth.box[k]).all():
        return None
    try:
        return _start_box(truth.box[k], *size, Path(), k)
    except HandsimError:
        return None


def hand_boxes(video: str, truth_path: Path, truth) -> tuple[np.ndarray, np.ndarray] | None:
    """(target, other) (N, 4) int boxes x, y, w, h [px], zeros where a hand is not seen, from
    the two-hand file beside the truth; None when there is none (or it holds one hand)."""
    path = hands_path(Path(truth_path))
    if not path.is_file():
        return None
    names = [p.name for p in image_files(video)] if Path(video).is_dir() else []
    _, other = clip_landmarks(path, len(truth), names, truth.box)
    if other is None:
        return None
    return (np.nan_to_num(truth.box).astype(np.int64),
            np.nan_to_num(keypoint_box(other)).astype(np.int64))


def _run(src, named, truth, masks, start, box, video, truth_path, masks_path, criterion,
         boxes=None, again=None) -> tuple[dict, int]:
    """``named`` (name, tracker) on the frames of ``src``: its run's metrics, and the number
    of frames; every answer checked (:func:`tracker.api.check_result`). ``again()`` makes a
    second instance for VOT's reset protocol (:mod:`~handsim.eval.scoring.resets`), run
    beside it; without it there are no VOT figures."""
    name, t = named
    n = 0
    centroids, lost, on = [], [], []
    answer_boxes = np.full((len(truth), 4), np.nan)
    truth_boxes = np.nan_to_num(truth.box)
    judged = score.judged_frames(truth.visible, truth.centroid)
    spent = 0.0
    protocol = None
    for k, frame in enumerate(src.frames()):
        if k >= len(truth):
            raise HandsimError(f"{truth_path} has {len(truth)} rows, fewer than the frames of "
                               f"{video} (frame {k} has none); the truth needs one row per frame")
        if masks is not None and k >= len(masks):
            raise HandsimError(f"{masks_path} has {len(masks)} masks, fewer than the frames of "
                               f"{video}; render them again with --masks")
        n = k + 1
        if k < start:
            centroids.append((np.nan, np.nan))
            lost.append(False)
            on.append(False)
            continue
        if k == start:
            r = check_result(name, t.init(frame, box))
            c = truth.centroid[k]
            answer_boxes[k] = box
            if again is not None:
                protocol = resets.ResetRun(len(truth), again, src.size,
                                           lambda r: check_result(name, r), second_failure(name))
                protocol.start(k)
        else:
            c0 = time.perf_counter()
            r = check_result(name, t.update(frame))
            spent += t.seconds() if isinstance(t, Replay) else time.perf_counter() - c0
            c = np.array(r.centroid)
            answer_boxes[k] = r.box
            if protocol is not None:
                restart = _restart_box(truth, k, src.size)
                protocol.step(k, frame, overlap.scored_box(c, r.box, r.lost), truth_boxes[k],
                              bool(judged[k]), restart is not None, restart)
        centroids.append(tuple(c))
        lost.append(bool(r.lost) and k > start)
        on.append(k == start or _on_target(c, k, truth, masks, criterion))
    if n <= start:
        return {}, n
    c = np.array(centroids, float)
    speed = np.r_[0.0, np.hypot(*np.diff(truth.centroid[:n], axis=0).T)]
    run = score.score_run(start=start, centroids=c, on_hand=np.array(on), lost=np.array(lost),
                          truth_centroids=truth.centroid[:n], visible=truth.visible[:n],
                          over_face=np.zeros(n, bool), speed=np.nan_to_num(speed),
                          posture=["unknown"] * n, light=np.ones(n), seconds=spent,
                          frame_size=src.size,
                          hand_boxes=None if boxes is None else boxes[0][:n],
                          other_boxes=None if boxes is None else boxes[1][:n])
    answered = score.answered(c, np.array(lost))
    answered[start] = True
    run.update(score.overlap_figures(c, answer_boxes[:n], answered, truth_boxes[:n],
                                     judged[:n], start, src.size))
    if protocol is not None:
        log = protocol.finish(score.fully_visible(truth.visible), judged)
        run.update(resets.figures(log.codes[:n], log.boxes[:n], truth_boxes[:n], judged[:n],
                                  src.size))
        if protocol.why:
            run["vot_failed"] = protocol.why
    return run, n


def _on_target(c: np.ndarray, k: int, truth, masks, criterion: str) -> bool:
    if not np.all(np.isfinite(c)):
        return False
    if masks is not None:
        x, y = int(np.floor(c[0])), int(np.floor(c[1]))
        return masks.hull_contains(k, x, y) if criterion == "hull" else masks.contains(k, x, y)
    x, y, w, h = truth.box[k]
    return bool(np.isfinite(x) and x <= c[0] < x + w and y <= c[1] < y + h)
