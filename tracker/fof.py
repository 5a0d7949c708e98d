"""Flocks of Features (Kolsch & Turk 2004) exactly as HandVu runs it: the paper's FoF baseline.

Start: 3 x 50 corners in the box, scored by colour probability times a location prior, the best
>= 0.5 kept, the rest of the 50 slots filled with random skin-coloured pixels, sub-pixel
refined. Each frame: pyramidal LK on every feature (lost when fewer than 15 survive); flock
centre = trimmed medoid; collisions (< 3 px) relocated to random skin pixels in a box of the
detection's size around the centre; features outside that box moved halfway to the centre in x
and y until inside; the output is the plain mean of all features. Features LK loses are
re-seeded as HandVu's ``LKPyramids`` does (:func:`tracker.flock.reseed_lost`): the survivors are
packed first, copies fill the rest, and the collision rule moves the copies to skin pixels.
The colour model is learnt at the start only (``InitializeTracking``), its RGB cube from 4 bins
a channel up. HandVu's re-initialisation by its posture recogniser is not part of FoF.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tracker import colour, flock, klt
from tracker import shared_fields as sf
from tracker.api import Tracker, TrackResult, box_around
from tracker.params import check, check_at_most, rng_field


@dataclass(frozen=True)
class FoFParams:
    """HandVu's default configuration (``config/default.conductor``, ``OpticalFlow.cpp``)."""

    n_features: int = sf.n_features()
    min_features: int = sf.min_features()
    xi_col: float = sf.xi_col()
    lk_win: int = sf.lk_win()
    lk_levels: int = sf.lk_levels()
    lk_max_error: float = sf.lk_max_error()
    relearn_s: float = rng_field(0.0, 1e6, 0.0, "[s] re-learn the colour model this often while "
                                 "tracking; 0: never (HandVu learns it at init only)")
    fps: float = rng_field(1.0, 1000.0, 30.0, "[Hz] frame rate, for relearn_s")
    seed: int = sf.seed()

    def __post_init__(self) -> None:
        check(self)
        check_at_most(self, "min_features", "n_features")


class FlockTracker(Tracker):
    """What FoF and HTFOA share: the start, the KLT step, the colour model, the output."""

    def __init__(self, params: FoFParams) -> None:
        super().__init__()
        self.p = params
        self.lk = klt.LKSettings(win=params.lk_win, levels=params.lk_levels,
                                 max_error=params.lk_max_error)

    # -- start ---------------------------------------------------------------------------
    def _init(self, frame: np.ndarray, box) -> TrackResult:
        p = self.p
        self.rng = np.random.default_rng(p.seed)
        x, y, w, h = box
        self.size = (w, h)
        self.colour = colour.learn_colour(frame, box)
        self.frames_since_learn = 0
        gray = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        x0, y0, x1, y1 = int(x), int(y), int(np.ceil(x + w)), int(np.ceil(y + h))
        corners = klt.corners_in_box(gray, (x0, y0, x1, y1), 3 * p.n_features)
        prior = np.clip(colour.elliptical_prior(x1 - x0, y1 - y0), 0, 1)

        def score(pts: np.ndarray) -> np.ndarray:
            px = np.clip(np.round(pts - (x0, y0)).astype(int), 0, (x1 - x0 - 1, y1 - y0 - 1))
            return self.colour.prob_at(frame, pts) * prior[px[:, 1], px[:, 0]]

        s = score(corners) if len(corners) else np.zeros(0)
        keep = flock.best_on_skin(corners, s, p.n_features)
        points = self._fill(keep, score, (x0, y0, x1, y1), frame.shape[:2])
        self.points = klt.refine(gray, points)
        self._init_groups()
        self._store_prev(frame)
        return self._result(False)

    def _fill(self, points, score, box, shape) -> np.ndarray:
        """Fill the remaining slots with random box pixels scoring >= 0.5, 3 px apart."""
        x0, y0, x1, y1 = box
        out = list(points)
        for _ in range(self.p.n_features - len(out)):
            cand = self.rng.uniform((x0, y0), (x1 - 1, y1 - 1), (flock.PLACE_TRIES, 2))
            s = score(cand)
            if out:
                near = np.sqrt(((cand[:, None] - np.asarray(out)[None]) ** 2).sum(-1)).min(1)
            else:
                near = np.full(len(cand), np.inf)
            good = np.flatnonzero((s >= flock.PLACE_MIN_PROB) & (near >= self.p.xi_col))
            out.append(cand[good[0]] if len(good) else cand[int(np.argmax(s))])
        return np.asarray(out, np.float32).reshape(-1, 2)

    def _init_groups(self) -> None:
        self.groups = np.zeros(len(self.points), np.int8)

    # -- per frame -----------------------------------------------------------------------
    def _update(self, frame: np.ndarray) -> TrackResult:
        x0, y0, x1, y1 = self.roi
        curr = cv2.cvtColor(frame[y0:y1, x0:x1], cv2.COLOR_RGB2GRAY)
        new, ok = klt.track(self.prev, curr, self.points, (x0, y0), self.lk)
        if ok.sum() < self.p.min_features:
            self.points = new
            return self._result(True)
        H, W = frame.shape[:2]
        self.points = np.clip(self._flock(new, ok, frame), 0, (W - 1, H - 1)).astype(np.float32)
        self._relearn(frame)
        self._store_prev(frame)
        return self._result(False)

    def _flock(self, points: np.ndarray, ok: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """HandVu's flocking: lost features re-seeded, trimmed-medoid centre, collisions, box
        centring."""
        w, h = self.size
        points = flock.reseed_lost(points, ok)
        D = flock.distances(points)
        centre = points[flock.trimmed_medoid(D)].astype(np.float64)  # a copy, kept as it was
        pts = self._relocate_collisions(points.astype(np.float64), centre, frame, D)
        return flock.centre_in_box(pts, centre, (w / 2, h / 2))

    def _relocate_collisions(self, pts: np.ndarray, centre: np.ndarray, frame: np.ndarray,
                             D: np.ndarray | None = None) -> np.ndarray:
        """Collision rule (eq. 8): one feature of each pair closer than xi_col is relocated."""
        D = flock.distances(pts) if D is None else D
        for i in flock.colliding(D, self.p.xi_col):
            pts = flock.place_randomly(pts, int(i), centre, self.size,
                                       lambda c: self.colour.prob_at(frame, c), self.p.xi_col,
                                       self.rng, frame.shape[:2])
        return pts

    def _relearn(self, frame: np.ndarray) -> None:
        self.frames_since_learn += 1
        if self.p.relearn_s == 0 or self.frames_since_learn < self.p.relearn_s * self.p.fps:
            return
        H, W = frame.shape[:2]
        w, h = self.size
        c = np.clip(self._centroid(), (w / 2, h / 2), (W - w / 2, H - h / 2))
        self.colour = colour.learn_colour(frame, box_around(c, w, h))
        self.frames_since_learn = 0

    def _store_prev(self, frame: np.ndarray) -> None:
        """Keep the grey crop the next frame's flow starts from (its region is known now)."""
        w, h = self.size
        search = box_around(self._centroid(), 2 * w, 2 * h)  # HandVu: centre +/- box size
        self.roi = klt.roi(self.points, search, self.lk.win, frame.shape)
        x0, y0, x1, y1 = self.roi
        self.prev = cv2.cvtColor(frame[y0:y1, x0:x1], cv2.COLOR_RGB2GRAY)

    def _centroid(self) -> np.ndarray:
        return self.points.mean(axis=0).astype(np.float64)

    def _result(self, lost: bool) -> TrackResult:
        c = self._centroid()
        w, h = self.size
        return TrackResult((float(c[0]), float(c[1])), box_around(c, w, h),
                           self.points.astype(np.float32).copy(), self.groups.copy(), lost)


class FoF(FlockTracker):
    """Flocks of Features, HandVu's implementation. See the module docstring."""

    name = "fof"

    def __init__(self, params: FoFParams | None = None) -> None:
        super().__init__(params or FoFParams())
