"""HTFOA: hand tracking by flocking with obstacle avoidance (Chen, Zheng, Chen, Zhang 2014).

FoF (:mod:`tracker.fof`, HandVu's start, KLT step and colour model) with the flocking model of
section 2.2 in place of HandVu's centring:

* Neighbour sets N_i: all features within xi_nby plus at least the N_nby nearest (eq. 4); the
  flock centre MF is the medoid (eq. 5), MF_nby(i) the medoid of N_i (eq. 6).
* A feature that fails KLT is held where it was (d_klt = 0, eq. 7); collisions closer than
  xi_col are relocated to random skin pixels in the flock region (d_ca, eq. 8); a stray, far
  from MF and from MF_nby(i) (eq. 9), is moved halfway to MF_nby(i) until within xi_nby (eq. 10).
* Split (eq. 11-12): when part of the flock is held by an obstacle, the flock splits into
  V_a = N_i and V_b = V - V_a, tracked independently like FoF flocks whose strays are dragged
  halfway to their own medoid until within xi_cen. After xi_t = 10 frames each sub-flock's
  move range (eq. 13, two halves) decides which was dragged by the obstacle, and that one is
  merged into the one that moved: its features are placed on skin pixels around the other's
  medoid.
* Distances scale with the start box: xi_cen = xi_nby = (w + h) / 4, xi_spl = (w + h) / 2.

Choices where the paper is silent, each a parameter:

* ``split_test``: eq. 11 printed as d(i, MF_nby(i)) > xi_spl never fires for a compact group of
  held features (its members' neighbourhoods stay inside it), so the default ``"neighbourhood"``
  measures d(MF_nby(i), MF): the group's own medoid left behind by the flock. ``"literal"``
  keeps the printed test.
* ``split_members``: V_a = N_i of the feature with the largest split distance (``"neighbours"``,
  eq. 12), or every feature nearer MF_nby(i) than MF (``"nearest"``).
* ``both_still``: if the move ranges differ by less than ``still_fraction`` x (w + h) / 2 (both
  stopped, or both moving alike), ``"wait"`` observes another xi_t frames (up to
  ``max_windows`` windows) before merging the smaller sub-flock into the larger; ``"larger"``
  merges at once.
* While split, the output is the mean of the sub-flock that has moved more so far; while their
  move ranges still tie (the first frames of a split, both 0), the one that continues the
  output's own motion from before the split (:func:`tracker.flock.continuing_group`), not the
  larger, which puts the output on the face whenever most features were caught there.
  ``groups`` labels V_b 0 and V_a 1. Outside a split the output is the mean of all features,
  as FoF's.
* Colour and lost features as HandVu, where the paper agrees: the colour model is learnt at
  the start only; a feature LK loses is held where it was (eq. 7), not re-seeded as FoF's.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from tracker import flock
from tracker.api import TrackResult
from tracker.fof import FlockTracker, FoFParams
from tracker.params import check, choice_field, rng_field


@dataclass(frozen=True)
class HTFOAParams(FoFParams):
    """HandVu's defaults plus the HTFOA additions (paper section 3 and Figure 3)."""

    n_nby: int = rng_field(1, 1000, 20, "least number of neighbours N_nby (best of 5..25)")
    xi_t: int = rng_field(2, 1000, 10, "[frames] observation time before the merge decision")
    cen_factor: float = rng_field(0.01, 10.0, 0.25, "xi_cen = cen_factor x (w + h)")
    nby_factor: float = rng_field(0.01, 10.0, 0.25, "xi_nby = nby_factor x (w + h)")
    spl_factor: float = rng_field(0.01, 10.0, 0.5, "xi_spl = spl_factor x (w + h)")
    split_test: str = choice_field("neighbourhood", "literal")
    split_members: str = choice_field("neighbours", "nearest")
    both_still: str = choice_field("wait", "larger")
    still_fraction: float = rng_field(0.0, 10.0, 0.1, "move ranges this close x (w+h)/2 tie")
    max_windows: int = rng_field(1, 100, 3, "xi_t windows to wait when undecided")

    def __post_init__(self) -> None:
        super().__post_init__()
        check(self)


class HTFOA(FlockTracker):
    """Hand tracking by flocking with obstacle avoidance. See the module docstring."""

    name = "htfoa"

    def __init__(self, params: HTFOAParams | None = None) -> None:
        super().__init__(params or HTFOAParams())

    def _init(self, frame: np.ndarray, box) -> TrackResult:
        w, h = box[2], box[3]
        p = self.p
        self.xi_cen = p.cen_factor * (w + h)
        self.xi_nby = p.nby_factor * (w + h)
        self.xi_spl = p.spl_factor * (w + h)
        self.still_px = p.still_fraction * (w + h) / 2
        self.split = False
        self.recent: deque = deque(maxlen=2)  # the last two outputs, for the split's choice
        return super()._init(frame, box)

    def _result(self, lost: bool) -> TrackResult:
        r = super()._result(lost)
        self.recent.append(np.array(r.centroid, np.float64))
        return r

    # -- one flock ---------------------------------------------------------------------------
    def _flock(self, points: np.ndarray, ok: np.ndarray, frame: np.ndarray) -> np.ndarray:
        pts = points.astype(np.float64)
        if self.split:
            return self._sub_flocks(pts, frame)
        p = self.p
        D = flock.distances(pts)
        mf = flock.medoid(D)
        nb = flock.neighbour_sets(D, self.xi_nby, p.n_nby)
        mf_nby = flock.neighbourhood_medoids(D, nb)
        dist = flock.split_candidates(D, mf, mf_nby, self.xi_spl, p.split_test)
        if dist.max() > self.xi_spl:
            trigger = int(np.argmax(dist))
            a = flock.split_members(D, nb, trigger, mf_nby, mf, p.split_members)
            if 2 <= a.sum() <= len(pts) - 2:
                self._start_split(a, pts)
                return self._sub_flocks(pts, frame)
        if len(flock.colliding(D, p.xi_col)):
            pts = self._relocate_collisions(pts, pts[mf].copy(), frame, D)
            # Relocation moved features, perhaps MF itself: the stray rule needs fresh medoids.
            D = flock.distances(pts)
            mf = flock.medoid(D)
            nb = flock.neighbour_sets(D, self.xi_nby, p.n_nby)
            mf_nby = flock.neighbourhood_medoids(D, nb)
        stray = flock.strays(D, mf, mf_nby, self.xi_cen, self.xi_nby)
        pts[stray] = flock.pull(pts[stray], pts[mf_nby[stray]], self.xi_nby)
        return pts

    # -- two sub-flocks ------------------------------------------------------------------------
    def _start_split(self, a: np.ndarray, pts: np.ndarray) -> None:
        self.split_from = self.recent[-1]
        self.split_velocity = self.recent[-1] - self.recent[0]
        self.split = True
        self.groups = a.astype(np.int8)
        self.tracks: list[list[np.ndarray]] = [[], []]
        self.windows = 1
        self.split_frames = 0

    def _sub_flocks(self, pts: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """Each sub-flock as a FoF flock around its own medoid MF_g (section 2.2)."""
        for g in (0, 1):
            idx = np.flatnonzero(self.groups == g)
            sub = pts[idx]
            centre = sub[flock.medoid(flock.distances(sub))].copy()
            sub = self._relocate_collisions(sub, centre, frame)
            far = np.hypot(*(sub - centre).T) > self.xi_cen
            sub[far] = flock.pull(sub[far], centre, self.xi_cen)
            pts[idx] = sub
            self.tracks[g].append(centre)
        self.split_frames += 1
        if self.split_frames >= self.p.xi_t * self.windows:
            pts = self._decide(pts, frame)
        return pts

    def _ranges(self) -> tuple[float, float]:
        """Move ranges (eq. 13) over the last xi_t frames (fewer at first) of each medoid."""
        n = self.p.xi_t + 1
        return tuple(flock.move_range(np.asarray(t[-n:])) for t in self.tracks)

    def _decide(self, pts: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """Merge the sub-flock the obstacle held into the one that moved (eq. 13)."""
        ra, rb = self._ranges()
        sizes = (np.count_nonzero(self.groups == 0), np.count_nonzero(self.groups == 1))
        if abs(ra - rb) < self.still_px:
            if self.p.both_still == "wait" and self.windows < self.p.max_windows:
                self.windows += 1
                return pts
            keep = int(np.argmax(sizes))
        else:
            keep = int(rb > ra)
        centre = self.tracks[keep][-1]
        for i in np.flatnonzero(self.groups != keep):
            pts = flock.place_randomly(pts, int(i), centre, self.size,
                                       lambda c: self.colour.prob_at(frame, c), self.p.xi_col,
                                       self.rng, frame.shape[:2])
        self.split = False
        self.groups = np.zeros(len(pts), np.int8)
        return pts

    def _hand_group(self) -> int:
        ranges = self._ranges()
        if abs(ranges[0] - ranges[1]) >= self.still_px:
            return int(ranges[1] > ranges[0])
        means = np.array([self.points[self.groups == g].mean(axis=0) for g in (0, 1)])
        return flock.continuing_group(means, self.split_from, self.split_velocity,
                                      self.split_frames)

    def _centroid(self) -> np.ndarray:
        if self.split and all(self.tracks):
            return self.points[self.groups == self._hand_group()].mean(axis=0).astype(np.float64)
        return super()._centroid()
