"""The sim-to-real gap: the same statistics measured on simulated clips and on real ones.

A clip is a stream of (RGB frame, hand box, face box) with the hand box from the truth (a real
clip's annotation, the bounds of its 21 landmarks; the simulator's 21 keypoints' bounds) and the
face box from scikit-image's LBP frontal-face cascade on both. Every frame is first fitted to
MEASURE_WIDTH px wide, so densities compare across cameras. Per frame (where the truth sees
the hand):

- ``speed_hw``: hand centroid motion over the last frame, in hand widths (box width);
- ``blur_px``: the motion blur along the motion, estimated from the hand's texture: a box blur
  of length L over a texture with one-pixel correlation divides the gradient's std along the
  motion by about sqrt(1 + L) against the one across it, so L = (across / along)^2 - 1
  (frames moving at least BLUR_MIN_SPEED px). It grows with the smear but reads long smears
  short on smooth texture (box blurs of 5, 9, 15 px on sigma-1 noise read 1.9, 4.9, 9.4): a
  scale to compare simulated and real clips by, not a length to quote;
- ``hand_r``, ``hand_g``, ``hand_r_spread``, ``face_r``, ``face_g``, ``face_r_spread``: the
  chromaticity (mean and spread of r) in the inner half of each box; ``hand_grain``,
  ``face_grain``: the fine grain of its grey there [DN] (:func:`~.image_measures.grain`);
  ``hs_overlap``: how alike their colours are there, the Bhattacharyya coefficient of their
  hue-saturation histograms, while the hand is away from the face (:mod:`~.colour_overlap`);
- ``corners_hand``, ``corners_face``, ``corners_background``: ``goodFeaturesToTrack`` corners
  (quality 0.01, 3 px apart) per 1000 px in each region; ``corners_around_hand``: their
  density in a ring around the hand box (RING of its size each side) over that inside it,
  away from the face: whether the hand stands out from what lies right behind it (where LK
  loses a real hand's features, which stay on the background at its edge);
- ``texture_flat``, ``texture_block_std``: the share of the frame's 8x8 grey
  blocks that are flat (spread under FLAT_DN) and the median block spread [DN]: how much fine
  grain walls and clothes show at the camera's resolution;
- ``noise_dark``, ``noise_mid``, ``noise_bright``: temporal noise [DN]: the std of the change
  since the last frame over sqrt(2), in still, flat 8x8 blocks (mean change under STILL_DN,
  spread under FLAT_DN), by the
  block's grey level (NOISE_BINS), what is left after a webcam's own denoising and compression;
- ``light_change``: the change of the picture's brightness since the last frame [%], the
  relative change of the mean grey over pixels in LIGHT_RANGE (not clipped) away from the hand
  (its box grown by LIGHT_HAND_MARGIN of its size each way) in both frames: flicker, the
  room's drift and the camera's exposure, which real webcams hold nearly still;
- ``survival_<k>_<bin>``: the share of LK features seeded in the hand box (every
  SEED_EVERY frames) still tracked and inside the true box k = 1, 5, 10 frames later, by the
  hand's mean speed over those frames (bins SPEED_BINS, in hand widths per frame), while the
  hand stays away from the face; ``survival_<k>_<bin>_face`` where the hand box overlaps the
  face box (by FACE_OVERLAP of its area) in any of those frames. A face catches features, so
  the two are different situations: pooling them would compare a suite of face crossings with
  real clips of hands before a plain wall.

A clip's value of a statistic is the median of its samples (``speed_hw_p95``: the 95th
percentile); the real value is that of all real samples pooled. The real range is the span
of the real clips' values, each widened by two of its bootstrap standard errors; "inside" means
the simulator's value lies in it.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping

import cv2
import numpy as np

from handsim.eval.fidelity.colour_overlap import hs_overlap, inner_half
from handsim.eval.fidelity.image_measures import blur_length, chroma, grain
from handsim.io.frame_stats import FLAT_DN, block_spread, temporal_noise

MEASURE_WIDTH = 640  # [px] every frame is fitted to this width before measuring
BLUR_MIN_SPEED = 2.0  # [px/frame] frames slower than this give no blur sample
CORNER_QUALITY, CORNER_DISTANCE = 0.01, 3
SEED_EVERY, HORIZONS, SEED_CORNERS = 5, (1, 5, 10), 50
LK = {"winSize": (21, 21), "maxLevel": 3,
      "criteria": (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 20, 0.03)}
SPEED_BINS = (("slow", 0.0, 0.05), ("medium", 0.05, 0.15), ("fast", 0.15, np.inf))
FACE_OVERLAP = 0.1  # share of the hand box's area over the face box: a window "at the face"
BOOTSTRAP, RNG_SEED = 200, 7
LIGHT_RANGE, LIGHT_HAND_MARGIN = (30, 220), 0.5  # [DN]; share of the hand box's size
RING = 0.25  # the ring around the hand box, each side, as a share of the box's size


def _clip_box(box, shape) -> tuple[int, int, int, int] | None:
    if box is None or not np.all(np.isfinite(box)) or box[2] < 4 or box[3] < 4:
        return None
    x, y, w, h = box
    x0, y0 = int(max(np.floor(x), 0)), int(max(np.floor(y), 0))
    x1, y1 = int(min(np.ceil(x + w), shape[1])), int(min(np.ceil(y + h), shape[0]))
    return (x0, y0, x1, y1) if x1 - x0 >= 4 and y1 - y0 >= 4 else None


def fit_width(frame: np.ndarray, *boxes):
    """The frame at MEASURE_WIDTH px wide, and the boxes scaled with it."""
    s = MEASURE_WIDTH / frame.shape[1]
    if s == 1:
        return frame, boxes
    out = cv2.resize(frame, (MEASURE_WIDTH, int(round(frame.shape[0] * s))),
                     interpolation=cv2.INTER_AREA)
    return out, tuple(None if b is None else np.asarray(b, float) * s for b in boxes)


class ClipMeter:
    """Collects the per-frame samples of one clip; feed frames in order with :meth:`add`."""

    def __init__(self) -> None:
        self.samples: dict[str, list[float]] = {}
        self.prev_centre: np.ndarray | None = None
        self.window: deque = deque(maxlen=max(HORIZONS) + 1)
        self.prev_gray: np.ndarray | None = None
        self.prev_lit: np.ndarray | None = None
        self.k = 0

    def _put(self, name: str, value: float) -> None:
        if np.isfinite(value):
            self.samples.setdefault(name, []).append(float(value))

    def add(self, frame: np.ndarray, hand_box, face_box) -> None:
        frame, (hand_box, face_box) = fit_width(frame, hand_box, face_box)
        gray = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        hb = _clip_box(hand_box, frame.shape)
        centre = None if hb is None else np.array([hand_box[0] + hand_box[2] / 2,
                                                   hand_box[1] + hand_box[3] / 2])
        if hb is not None:
            self._hand(frame, gray, hand_box, centre)
        self.prev_centre = centre
        self._region("face", frame, gray, inner_half(face_box, frame.shape))
        hand_at_face = at_face(hand_box, face_box)
        self._corners(gray, hb, _clip_box(face_box, frame.shape), hand_at_face)
        self._put("hs_overlap", np.nan if hand_at_face else hs_overlap(frame, hand_box, face_box))
        self.window.append((gray, hb, None if hand_box is None else hand_box[2], hand_at_face))
        self._survival()
        spread = block_spread(gray)
        self._put("texture_flat", float((spread < FLAT_DN).mean()))
        self._put("texture_block_std", float(np.median(spread)))
        if self.prev_gray is not None and self.prev_gray.shape == gray.shape:
            for name, value in temporal_noise(self.prev_gray, gray).items():
                self._put(f"noise_{name}", value)
        self._light(gray, hand_box)
        self.prev_gray = gray
        self.k += 1

    def _light(self, gray: np.ndarray, hand_box) -> None:
        """``light_change`` against the last frame (see the module docstring)."""
        lit = cv2.inRange(gray, *LIGHT_RANGE)
        if hand_box is not None:
            x, y, w, h = (float(v) for v in hand_box)
            m = LIGHT_HAND_MARGIN
            x0, y0 = int(max(x - m * w, 0)), int(max(y - m * h, 0))
            lit[y0:int(max(y + (1 + m) * h, 0)), x0:int(max(x + (1 + m) * w, 0))] = 0
        if self.prev_lit is not None and self.prev_lit.shape == lit.shape:
            both = cv2.bitwise_and(lit, self.prev_lit)
            if cv2.countNonZero(both):
                before = cv2.mean(self.prev_gray, both)[0]
                self._put("light_change", 100 * abs(cv2.mean(gray, both)[0] / before - 1))
        self.prev_lit = lit

    def _region(self, region: str, frame: np.ndarray, gray: np.ndarray, box) -> None:
        """Colour and grain of the inner ``box`` (x0, y0, x1, y1) of the hand or face."""
        if box is not None:
            sl = np.s_[box[1]:box[3], box[0]:box[2]]
            r, g, spread = chroma(frame[sl])
            self._put(f"{region}_r", r)
            self._put(f"{region}_g", g)
            self._put(f"{region}_r_spread", spread)
            self._put(f"{region}_grain", grain(gray[sl]))

    def _hand(self, frame, gray, hand_box, centre) -> None:
        inner = inner_half(hand_box, frame.shape)
        self._region("hand", frame, gray, inner)
        if self.prev_centre is None:
            return
        motion = centre - self.prev_centre
        speed = float(np.hypot(*motion))
        self._put("speed_hw", speed / hand_box[2])
        if speed >= BLUR_MIN_SPEED and inner is not None:
            crop = gray[inner[1]:inner[3], inner[0]:inner[2]]
            self._put("blur_px", blur_length(crop, motion / speed))

    def _corners(self, gray, hb, fb, hand_at_face: bool) -> None:
        found = cv2.goodFeaturesToTrack(gray, 5000, CORNER_QUALITY, CORNER_DISTANCE)
        pts = np.zeros((0, 2)) if found is None else found.reshape(-1, 2)
        taken = np.zeros(gray.shape, bool)
        for name, b in (("corners_hand", hb), ("corners_face", fb)):
            if b is None:
                continue
            self._put(name, 1000 * _count(pts, b) / _area(b))
            x0, y0, x1, y1 = b
            taken[y0:y1, x0:x1] = True
        free = (~taken).sum()
        if free:
            xi, yi = pts[:, 0].astype(int), pts[:, 1].astype(int)
            self._put("corners_background", 1000 * (~taken[yi, xi]).sum() / free)
        n_hand = 0 if hb is None or hand_at_face else _count(pts, hb)
        if n_hand:
            x0, y0, x1, y1 = hb
            gx, gy = RING * (x1 - x0), RING * (y1 - y0)
            big = (int(max(x0 - gx, 0)), int(max(y0 - gy, 0)),
                   int(min(x1 + gx, gray.shape[1])), int(min(y1 + gy, gray.shape[0])))
            ring = _area(big) - _area(hb)
            if ring > 0:
                around = (_count(pts, big) - n_hand) / ring
                self._put("corners_around_hand", around / (n_hand / _area(hb)))

    def _survival(self) -> None:
        """Features seeded SEED_EVERY frames apart, followed to each horizon once it is here."""
        n = len(self.window)
        start = self.k - (n - 1)
        if n < max(HORIZONS) + 1 or start % SEED_EVERY:
            return
        gray0, hb0, w0, face = self.window[0]
        if hb0 is None:
            return
        x0, y0, x1, y1 = hb0
        found = cv2.goodFeaturesToTrack(gray0[y0:y1, x0:x1], SEED_CORNERS, CORNER_QUALITY,
                                        CORNER_DISTANCE)
        if found is None:
            return
        pts = (found.reshape(-1, 2) + (x0, y0)).astype(np.float32)
        alive = np.ones(len(pts), bool)
        centres = [np.array([(x0 + x1) / 2, (y0 + y1) / 2])]
        for step in range(1, max(HORIZONS) + 1):
            gray, hb, _, face_now = self.window[step]
            face = face or face_now
            nxt, status, _ = cv2.calcOpticalFlowPyrLK(self.window[step - 1][0], gray,
                                                      pts.reshape(-1, 1, 2), None, **LK)
            pts, alive = nxt.reshape(-1, 2), alive & (status.reshape(-1) == 1)
            if hb is None:
                return  # the truth lost the hand: this window cannot be judged
            centres.append(np.array([(hb[0] + hb[2]) / 2, (hb[1] + hb[3]) / 2]))
            if step in HORIZONS:
                inside = ((pts[:, 0] >= hb[0]) & (pts[:, 0] < hb[2]) & (pts[:, 1] >= hb[1])
                          & (pts[:, 1] < hb[3]))
                speed = np.mean(np.hypot(*np.diff(np.array(centres), axis=0).T)) / w0
                where = "_face" if face else ""
                for name, lo, hi in SPEED_BINS:
                    if lo <= speed < hi:
                        self._put(f"survival_{step}_{name}{where}", float((alive & inside).mean()))


def _count(pts: np.ndarray, box) -> int:
    """How many points (N, 2) lie inside ``box`` (x0, y0, x1, y1)."""
    x0, y0, x1, y1 = box
    return int(((pts[:, 0] >= x0) & (pts[:, 0] < x1) & (pts[:, 1] >= y0) & (pts[:, 1] < y1)).sum())


def _area(box) -> int:
    x0, y0, x1, y1 = box
    return (x1 - x0) * (y1 - y0)


def at_face(hand_box, face_box) -> bool:
    """Whether the hand box (x, y, w, h) lies over the face box by FACE_OVERLAP of its area."""
    if hand_box is None or face_box is None:
        return False
    hx, hy, hw, hh = (float(v) for v in hand_box)
    fx, fy, fw, fh = (float(v) for v in face_box)
    ix = max(0.0, min(hx + hw, fx + fw) - max(hx, fx))
    iy = max(0.0, min(hy + hh, fy + fh) - max(hy, fy))
    return ix * iy >= FACE_OVERLAP * max(hw * hh, 1e-9)


def summarise(samples: Mapping[str, list[float]]) -> dict[str, float]:
    """A clip's (or a pool's) value of each statistic."""
    out = {}
    for name, values in samples.items():
        v = np.asarray(values, float)
        out[name] = float(np.median(v))
        if name == "speed_hw":
            out["speed_hw_p95"] = float(np.percentile(v, 95))
    return out


def _spread(values: list[float], p95: bool) -> float:
    """A bootstrap standard error of a clip's median (or 95th percentile)."""
    v = np.asarray(values, float)
    if len(v) < 2:
        return 0.0
    idx = np.random.default_rng(RNG_SEED).integers(0, len(v), (BOOTSTRAP, len(v)))
    stat = np.percentile(v[idx], 95, axis=1) if p95 else np.median(v[idx], axis=1)
    return float(np.std(stat))


def pool(clips: Iterable[Mapping[str, list[float]]]) -> dict[str, list[float]]:
    """All clips' samples of each statistic together."""
    pooled: dict[str, list[float]] = {}
    for clip in clips:
        for k, v in clip.items():
            pooled.setdefault(k, []).extend(v)
    return pooled


def compare(sim: Mapping[str, list[float]], real_clips: list[Mapping[str, list[float]]]
            ) -> dict[str, dict]:
    """{statistic: {"sim", "real", "ratio", "inside", "low", "high", "n_sim", "n_real",
    "by_clip"}} for every statistic both sides measured (``n_*``: how many samples each side's
    value rests on; ``by_clip``: each real clip's own value, in ``real_clips``' order, None
    where it has no sample: which clip sets which end of the range)."""
    pooled = pool(real_clips)
    s, r = summarise(sim), summarise(pooled)
    out = {}
    for name in sorted(set(s) & set(r)):
        base = "speed_hw" if name == "speed_hw_p95" else name
        lows, highs, by_clip = [], [], []
        for clip in real_clips:
            if base in clip and clip[base]:
                value = summarise({base: clip[base]})[name]
                e = 2 * _spread(clip[base], name == "speed_hw_p95")
                lows.append(value - e)
                highs.append(value + e)
                by_clip.append(round(value, 4))
            else:
                by_clip.append(None)
        lo, hi = min(lows), max(highs)
        out[name] = {"sim": round(s[name], 4), "real": round(r[name], 4),
                     "ratio": round(s[name] / r[name], 3) if r[name] else None,
                     "inside": bool(lo <= s[name] <= hi), "low": round(lo, 4),
                     "high": round(hi, 4), "n_sim": len(sim[base]), "n_real": len(pooled[base]),
                     "by_clip": by_clip}
    return out


def one_sided(sim: Mapping[str, list[float]], real_clips: list[Mapping[str, list[float]]]
              ) -> dict[str, dict[str, float]]:
    """{"sim": ..., "real": ...}: each side's value of the statistics only that side has
    samples of (situations the other does not show, such as a fast hand crossing the face):
    not compared, only shown."""
    s, r = summarise(sim), summarise(pool(real_clips))
    return {"sim": {k: round(v, 4) for k, v in s.items() if k not in r},
            "real": {k: round(v, 4) for k, v in r.items() if k not in s}}


def measure(stream: Iterable[tuple[np.ndarray, object, object]]) -> dict[str, list[float]]:
    """The samples of one clip given as (frame, hand box, face box) in order."""
    meter = ClipMeter()
    for frame, hand, face in stream:
        meter.add(frame, hand, face)
    return meter.samples
