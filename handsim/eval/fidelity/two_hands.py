"""How two hands move together, measured the same way on real and simulated clips.

Both sides are read into the same arrays: (N, 21, 2) landmarks [px] of the target hand and of
the other hand, NaN where that hand is not found. A real or rendered clip's ``NAME.hands.csv``
(``frame,hand,detected,score,x0,y0,...,x20,y20``, two rows per frame) is read by
:func:`read_hands`, a simulated clip's env info stream by :class:`InfoHands`. Lengths are in
hand widths: the clip's median of both hands' index MCP to little MCP distance (landmarks 5 and
17, the palm width :func:`handsim.world.anatomy.ratios` measures), one scale for the clip so a
hand turning edge-on does not stretch the distances of its frames. Per clip (samples, pooled
over clips by :func:`handsim.eval.fidelity.meter.pool`):

- ``hands_distance_hw``: the distance between the hands' centres (centroids of their 21
  landmarks) in each frame both are found; summarised as the median and the
  DISTANCE_PERCENTILE-th percentile (``hands_distance_hw_p10``: how close they come);
- ``crossings`` and ``two_hand_s``: how many times their landmark boxes start to overlap, and
  the seconds of footage with both hands found; ``crossings_per_s`` is their ratio (pooled:
  all crossings over all seconds);
- ``crossing_speed_hw``: per crossing onset, the mean relative speed of the two centres
  [hand widths per frame] over the ONSET_WINDOW frames each side of it;
- ``other_speed_hw``: the other hand's speed [hand widths per frame] in frames where the
  target moves faster than MOVING_HW.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError
from handsim.eval.fidelity.meter import pool
from handsim.eval.formats.hands_csv import FOUND_SHARE
from handsim.eval.formats.landmarks_csv import matching_hand, read_landmark_rows
from handsim.world.anatomy import CHAINS

#: Index MCP and little MCP (landmarks 5, 17): the palm's width across the knuckles.
WIDTH_ENDS = (int(CHAINS[0, 0]), int(CHAINS[3, 0]))
#: [percentile] the close end of the hands' distance: how near they come, not a single frame.
DISTANCE_PERCENTILE = 10
#: [hand widths per frame] the target "moves" above this: a held hand's detected landmarks
#: jitter by about 0.01-0.04 hand widths a frame, so slower is no motion.
MOVING_HW = 0.05
#: [frames] each side of a crossing onset whose relative speed is its speed: about 0.07 s at
#: 30 fps, the approach into the overlap, not the hands' drift seconds before or after.
ONSET_WINDOW = 2
#: [frames] a crossing onset is judged against the last frame both hands were found within
#: this many frames (a detector loses one of two touching hands for a frame or two); after a
#: longer gap it cannot be told whether the overlap is new, and none is counted.
MAX_GAP = 5
#: [fps] a clip's rate when no video beside its landmark file says otherwise (a webcam's).
DEFAULT_FPS = 30.0
#: Videos looked for beside NAME.hands.csv for its rate.
VIDEO_SUFFIXES = (".mp4", ".mov", ".avi", ".mkv", ".webm", ".m4v")
#: The statistics, in the order they are shown, with their units.
STATS = {"hands_distance_hw": "hand widths, median", "hands_distance_hw_p10":
         f"hand widths, {DISTANCE_PERCENTILE}th percentile", "crossings_per_s": "per second",
         "crossing_speed_hw": "hand widths per frame", "other_speed_hw": "hand widths per frame"}


def hand_width_px(*hands: np.ndarray) -> float:
    """The clip's hand width [px]: the median over every frame of each (N, 21, 2) hand of the
    index MCP to little MCP distance; NaN where no hand is found."""
    i, j = WIDTH_ENDS
    spans = np.concatenate([np.hypot(*(h[:, i] - h[:, j]).T) for h in hands])
    spans = spans[np.isfinite(spans) & (spans > 0)]
    return float(np.median(spans)) if len(spans) else float("nan")


def _found(hand: np.ndarray) -> np.ndarray:
    return np.isfinite(hand).all(axis=(1, 2))


def _overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,) whether the landmark boxes of two (N, 21, 2) hands overlap (False where either is
    not found)."""
    with np.errstate(invalid="ignore"):
        lo = np.maximum(a.min(axis=1), b.min(axis=1))
        hi = np.minimum(a.max(axis=1), b.max(axis=1))
        return (hi > lo).all(axis=1)


def crossing_onsets(target: np.ndarray, other: np.ndarray) -> list[int]:
    """Frames where the two hands' landmark boxes overlap and did not in the last frame both
    were found, that frame at most MAX_GAP frames back."""
    both = np.flatnonzero(_found(target) & _found(other))
    over = _overlap(target, other)
    return [int(k) for prev, k in zip(both[:-1], both[1:], strict=True)
            if k - prev <= MAX_GAP and over[k] and not over[prev]]


def _steps(x: np.ndarray) -> np.ndarray:
    """(N,) |x[k] - x[k - 1]| for (N, 2) points, NaN at 0 and where either is NaN."""
    out = np.full(len(x), np.nan)
    if len(x) > 1:
        out[1:] = np.hypot(*(x[1:] - x[:-1]).T)
    return out


def clip_samples(target: np.ndarray, other: np.ndarray, fps: float) -> dict[str, list[float]]:
    """The samples of one clip (see the module docstring) from the (N, 21, 2) landmarks of its
    target and other hand [px], NaN where not found; empty where both are never found."""
    both = _found(target) & _found(other)
    width = hand_width_px(target, other)
    if not both.any() or not np.isfinite(width):
        return {}
    ct, co = target.mean(axis=1), other.mean(axis=1)
    distance = np.hypot(*(ct - co).T) / width
    relative = _steps(ct - co) / width
    onsets = crossing_onsets(target, other)
    speeds = []
    for k in onsets:
        near = relative[max(k - ONSET_WINDOW + 1, 0):k + ONSET_WINDOW + 1]
        near = near[np.isfinite(near)]
        if len(near):
            speeds.append(float(near.mean()))
    vt, vo = _steps(ct) / width, _steps(co) / width
    with np.errstate(invalid="ignore"):
        moving = (vt > MOVING_HW) & np.isfinite(vo)
    return {"hands_distance_hw": distance[both].tolist(), "crossings": [float(len(onsets))],
            "two_hand_s": [float(both.sum()) / fps], "crossing_speed_hw": speeds,
            "other_speed_hw": vo[moving].tolist()}


def summarise(samples: Mapping[str, list[float]]) -> dict[str, float]:
    """Each statistic's value from one clip's (or a pool's) samples; a statistic with no
    sample is left out."""
    out: dict[str, float] = {}
    d = np.asarray(samples.get("hands_distance_hw", []), float)
    if len(d):
        out["hands_distance_hw"] = float(np.median(d))
        out["hands_distance_hw_p10"] = float(np.percentile(d, DISTANCE_PERCENTILE))
    seconds = float(np.sum(samples.get("two_hand_s", [])))
    if seconds > 0:
        out["crossings_per_s"] = float(np.sum(samples.get("crossings", []))) / seconds
    for name in ("crossing_speed_hw", "other_speed_hw"):
        if samples.get(name):
            out[name] = float(np.median(samples[name]))
    return out


def _count(samples: Mapping[str, list[float]], name: str) -> int:
    """How many samples a statistic rests on (frames for the rate: frames both hands found)."""
    base = {"hands_distance_hw_p10": "hands_distance_hw", "crossings_per_s":
            "hands_distance_hw"}.get(name, name)
    return len(samples.get(base, []))


def compare(sim: Mapping[str, list[float]] | None, real_clips: list[Mapping[str, list[float]]]
            ) -> dict[str, dict]:
    """{statistic: {"sim", "real", "low", "high", "inside", "by_clip", "n_sim", "n_real"}} for
    every statistic a real clip measured: ``by_clip`` each real clip's value (None where it
    has no sample), ``low``-``high`` their span, ``real`` the pooled real value; ``sim`` and
    ``inside`` None where the simulated clips show no two hands (``sim`` None or empty)."""
    pooled = pool(real_clips)
    real, s = summarise(pooled), summarise(sim or {})
    per_clip = [summarise(c) for c in real_clips]
    out = {}
    for name in (n for n in STATS if n in real):
        by_clip = [None if name not in c else round(c[name], 4) for c in per_clip]
        values = [v for v in by_clip if v is not None]
        lo, hi = min(values), max(values)
        value = s.get(name)
        out[name] = {"sim": None if value is None else round(value, 4),
                     "real": round(real[name], 4), "low": lo, "high": hi,
                     "inside": None if value is None else bool(lo <= round(value, 4) <= hi),
                     "by_clip": by_clip, "n_sim": _count(sim or {}, name),
                     "n_real": _count(pooled, name)}
    return out


def read_hands(path: Path) -> tuple[np.ndarray, np.ndarray, float]:
    """(target, other, fps) of a ``NAME.hands.csv``: each hand's (N, 21, 2) landmarks [px],
    NaN where not found. The target is the identity whose landmarks match ``NAME.truth.csv``
    beside it when there is one (:func:`~handsim.eval.formats.landmarks_csv.matching_hand`),
    else ``A``; the rate is the video's beside it (``NAME.mp4`` ...), else DEFAULT_FPS."""
    from handsim.eval.formats.truth_csv import read_truth

    path = Path(path)
    rows = read_landmark_rows(path)
    if sorted({hand for _, hand, _ in rows}) not in (["A", "B"], ["A"], ["B"], []):
        raise HandsimError(f"{path}: not a two-hand landmark file (its hand column must name "
                           "A or B in each row)")
    try:
        frames = [int(key) for key, _, _ in rows]
    except ValueError:
        raise HandsimError(f"{path}: the frame column must hold frame numbers") from None
    n = max(frames, default=-1) + 1
    hands = {h: np.full((n, 21, 2), np.nan) for h in "AB"}
    for k, (_, hand, kp) in zip(frames, rows, strict=True):
        hands[hand][k] = kp
    stem = path.name.removesuffix(".hands.csv")
    truth = path.with_name(stem + ".truth.csv")
    target = "A"
    if truth.is_file() and n:
        box = read_truth(truth).box
        if len(box) >= n:
            target = matching_hand(hands, box[:n])
    other = "B" if target == "A" else "A"
    return hands[target], hands[other], _fps(path.with_name(stem))


def _fps(stem: Path) -> float:
    """The rate of the video ``stem`` + a video suffix, else DEFAULT_FPS."""
    from tracker.live.sources import SourceError, open_source

    for suffix in VIDEO_SUFFIXES:
        video = stem.with_name(stem.name + suffix)
        if video.is_file():
            try:
                src = open_source(str(video), announce=lambda _: None)
            except SourceError as exc:
                raise HandsimError(str(exc)) from None
            src.close()
            return float(src.fps) if src.fps > 0 else DEFAULT_FPS
    return DEFAULT_FPS


def real_files(folder: Path) -> list[Path]:
    """Every ``*.hands.csv`` in ``folder``, sorted."""
    return sorted(Path(folder).glob("*.hands.csv"))


def measure_files(files: list[Path]) -> list[dict[str, list[float]]]:
    """The samples of each landmark file (:func:`read_hands`, :func:`clip_samples`)."""
    return [clip_samples(*read_hands(f)) for f in files]


class InfoHands:
    """Both hands of a simulated clip, collected from its env info one frame at a time
    (:meth:`add`): the target's ``hand_keypoints`` and the other's ``other_hand_keypoints``,
    each counted as found where at least FOUND_SHARE of its keypoints is visible
    (``*_keypoints_visible``). A scenario without the other hand (the keys absent, or never
    visible) gives no samples."""

    def __init__(self, fps: float) -> None:
        self.fps = fps
        self.target: list[np.ndarray] = []
        self.other: list[np.ndarray] = []

    def add(self, info: Mapping) -> None:
        self.target.append(_hand(info, "hand_keypoints", "hand_keypoints_visible"))
        self.other.append(_hand(info, "other_hand_keypoints", "other_hand_keypoints_visible"))

    def samples(self) -> dict[str, list[float]]:
        if not self.target:
            return {}
        return clip_samples(np.stack(self.target), np.stack(self.other), self.fps)


def _hand(info: Mapping, points: str, visible: str) -> np.ndarray:
    kp, seen = info.get(points), info.get(visible)
    if kp is None or seen is None or np.mean(seen) < FOUND_SHARE:
        return np.full((21, 2), np.nan)
    return np.asarray(kp, np.float64).reshape(21, 2)
