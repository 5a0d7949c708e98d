"""The guided flock: HTFOA's KLT flock, cut into k sub-flocks, guided by a colour-and-motion
particle filter, and able to find the hand again after a loss. The project's own tracker.

The paper's conclusion names what HTFOA lacks: more than two sub-flocks, luminance changes, two
hands. On real footage flocks hold slow motion and lose fast motion, where blur and distance
beat KLT; MSEPF holds fast motion and loses slow scenes, where its colour window slides onto a
face. Each frame here:

1. **Flock** (HTFOA / FoF): pyramidal LK on every feature, started at the motion predicted
   from the output's velocity (so motion beyond the pyramid's reach is followed when it is
   steady); lost features re-seeded as HandVu does; collisions moved to skin pixels; features
   kept within the box around the output (HandVu's centring).
2. **k sub-flocks** (:mod:`tracker.subflock`): the flock is cut where its features are further
   apart than a link length; each group is scored by its size, its likelihood and its distance
   from the predicted position; the output is the best group's median. Groups far from it
   (features caught on the face, hair or background) are re-seeded on the hand.
3. **Likelihood layer** (MSEPF's strength, :mod:`tracker.likelihood`): particles with
   constant-velocity dynamics, mean-shifted on L = skin x motion around the prediction, at a
   resolution set by the hand's size (``map_cells`` px across it). When the flock stops while
   the hand moved fast (caught on what it crossed), or too few features survive, the
   particles lead and the flock is re-seeded there; otherwise the
   flock, more precise, leads and stray particles are brought back to it. The flock's output
   then takes one mean-shift step on L in a hand-sized window (``recentre``): features are
   densest on the fingers and the palm's edge, the hand's centre is where its skin is.
4. **Re-detection**: when neither the flock nor the particles see skin (mean L under
   ``lost_below``), the frame is ``lost`` and, from the next frame, skin blobs of the hand's size
   are searched: near the last position for ``near_frames`` frames, then in the whole frame.
   ``lost`` is per frame: ``update`` goes on, and the track resumes where the hand is found.
   A hand that **leaves the frame** (its centre predicted past the edge, or its window cut by
   the edge holding little of its skin) is lost until a moving skin blob cut by the edge comes
   in: what the flock holds at the exit meanwhile (a skin-coloured chair) is never learnt.
5. **Colour that follows the light**: every ``learn_every`` frames in which flock and particles
   agree, the hue-saturation model is blended (``learn_rate``) with one learnt from the pixels
   around the hand group's features only: it follows the light without learning the face.

6. **The face, an obstacle** (:mod:`tracker.face`; the paper's obstacle avoidance, eq. 3):
   the face's box, searched every ``face_every`` frames, is where still skin weighs
   ``face_floor`` (nothing) in L, so particles and re-detection never take a still face; a flock
   on the face leads unless moving skin is likelier at the particles (the hand leaving it).

Two hands: the particles lead only from a stuck or lost flock (a second, moving hand beside a
still tracked one has the likelier window). One parameter set for all suites and clips; each
value in :class:`~tracker.guided_params.GuidedParams` says where it comes from (what was
measured: docs/tuning.md). Known weaknesses: a bare forearm is skin too, so more
re-centring would pull the output toward the wrist; a hand that comes back into the frame
slowly (under ``enter_factor`` x its size within the frames its blob touches the edge) is not
found again.
"""

from __future__ import annotations

import cv2
import numpy as np

from tracker import colour, face, flock, kernels, klt, likelihood, particles, subflock
from tracker.api import Tracker, TrackResult, box_around
from tracker.guided_params import GuidedParams
from tracker.recovery import Recovery


class Guided(Recovery, Tracker):
    """The guided flock. See the module docstring."""

    name = "guided"
    recovers = True

    def __init__(self, params: GuidedParams | None = None) -> None:
        super().__init__()
        self.p = params or GuidedParams()
        self.lk = klt.LKSettings(win=self.p.lk_win, levels=self.p.lk_levels,
                                 max_error=self.p.lk_max_error)

    # -- start -----------------------------------------------------------------------------
    def _init(self, frame: np.ndarray, box) -> TrackResult:
        kernels.load("mean_shift")  # where numba is missing, init says what to install
        p = self.p
        self.rng = np.random.default_rng(p.seed)
        x, y, w, h = box
        self.size = np.array([w, h], np.float64)
        self.span = (w + h) / 2
        self.scale = likelihood.map_scale(self.size, self.p.map_cells)
        self.spread = likelihood.spread_kernel(self.p.motion_spread, self.scale)
        self.model = colour.learn_hue_sat(frame, box)
        self.gray = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        self.frames = self.frames_lost = 0
        self._found(frame, np.array([x + w / 2, y + h / 2]))
        self.skin0 = max(self._skin_share(frame, self.out), 1e-6)
        self.faces = face.FaceWatch(p.face_every, p.face_hold, p.face_whole_every)
        self._face(self.faces.start(frame))
        return self._result(False)

    def _found(self, frame: np.ndarray, centre: np.ndarray) -> None:
        """(Re)start flock and particles on the hand at ``centre``."""
        self.out = np.asarray(centre, np.float64).copy()
        self.vel = np.zeros(2)
        self.pos = np.tile(self.out, (self.p.n_particles, 1))
        self.pvel = np.zeros_like(self.pos)
        self.points = self._seed(frame, self.out)
        self.groups = np.zeros(len(self.points), np.int8)
        self.lost = self.exited = False

    def _seed(self, frame: np.ndarray, centre: np.ndarray) -> np.ndarray:
        """n features around ``centre``: the box's corners on skin, best first, then random
        skin pixels (FoF's start, on the hue-saturation model)."""
        x, y, w, h = box_around(centre, *self.size)
        H, W = frame.shape[:2]
        x0, y0 = int(np.clip(x, 0, W - 1)), int(np.clip(y, 0, H - 1))
        x1, y1 = int(np.clip(np.ceil(x + w), x0 + 1, W)), int(np.clip(np.ceil(y + h), y0 + 1, H))
        corners = klt.corners_in_box(self.gray, (x0, y0, x1, y1), 3 * self.p.n_features)
        keep = flock.best_on_skin(corners, self.model.prob_at(frame, corners),
                                  self.p.n_features)
        fill = flock.place_many(self.p.n_features - len(keep), centre, tuple(self.size),
                                lambda c: self.model.prob_at(frame, c), self.rng, (H, W))
        pts = np.concatenate([keep.reshape(-1, 2), fill]).astype(np.float32)
        return klt.refine(self.gray, pts)

    # -- per frame -------------------------------------------------------------------------
    def _update(self, frame: np.ndarray) -> TrackResult:
        prev, self.gray = self.gray, cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        self.frames += 1
        self._face(self.faces.update(frame))
        if self.lost:
            return self._redetect(frame, prev)
        predicted = self.out + self.vel
        if not self.exited and self._leaving(frame, predicted):
            self.exited, self.entering = True, None
        if self.exited and self._reenter(frame, prev):
            return self._result(False)
        L, skin, moving, origin = self._map(frame, prev, predicted)
        integrals = likelihood.moment_integrals(L)
        integral = integrals[..., 0]
        pf_centre = self._particles(origin, integrals)
        pts, ok = self._klt(prev, predicted)
        fl = self._flock_estimate(pts, ok, integral, origin, predicted)
        # Both candidates judged alike: the mean L of a box-sized window at each.
        window = self.size / self.scale
        at = np.stack([pf_centre, pf_centre if fl is None else fl[0]])
        pf_rho, flock_rho = likelihood.window_means(integral, self._to_map(at, origin), window)
        # The flock, more precise, leads unless the particles are clearly likelier; but a
        # flock that stopped while the hand was moving fast is caught on something (the face
        # it just crossed): then the likelier leads.
        stuck = fl is not None and subflock.stuck(fl[0] - self.out, self.vel,
                                                   self.p.fast_factor * self.span)
        on_face = fl is not None and bool(face.inside(fl[0], self.face_region)[0])
        margin = self.p.stuck_margin if stuck else self.p.flock_margin
        flock_leads = fl is not None and flock_rho + margin >= pf_rho
        if on_face and not stuck:
            # A flock on the face holds unless the hand's own motion says otherwise:
            # moving skin (skin x motion) likelier at the particles than at the flock. A hand
            # still over the face keeps its flock; a hand leaving it takes the track along.
            moved = likelihood.window_means(cv2.integral(skin * moving, sdepth=cv2.CV_64F),
                                            self._to_map(at, origin), window)
            flock_leads = bool(moved[1] + self.p.stuck_margin >= moved[0])
        if flock_leads:
            out, pts, labels, hand, centres = fl
            # A hand cut by the frame's edge hugs it: the window's far side, beyond the edge,
            # is lost, and its skin centroid would lie toward the wrist. There the step is
            # taken in the window's half against the edge.
            centre, size = likelihood.edge_window(out, self.size, frame.shape[:2])
            local = self._to_map(centre, origin)[0]
            # Over the face, skin is no guide to the hand's centre (the face's, still, weighs
            # nothing in L and the forearm's below it does): the flock's median stands.
            for _ in range(0 if on_face else self.p.recentre):
                local = likelihood.window_centroid(L, local, size / self.scale)
            out = local * self.scale + origin
            best = max(flock_rho, pf_rho)
            strays = (labels < 0) | subflock.strays_of(labels, hand, centres,
                                                       self.p.keep_factor * 2 * self.span)
            groups = np.where(strays | (labels == hand), 0, 1 + labels)
            on_hand = pts[labels == hand]
            self._recall_particles(out)
        else:
            out, best, pts = pf_centre, pf_rho, self.points
            strays = np.ones(len(pts), bool)
            groups, on_hand = np.zeros(len(pts), np.intp), pts[:0]
        # A hand held still over the face is where its flock is: the face's still skin,
        # weightless in L, is no sign of a loss.
        if best < self.p.lost_below and not (on_face and flock_leads):
            # Out of the frame the hand comes back only through its edge (:meth:`_reenter`):
            # re-detection, which takes still skin, would take what lies at the exit.
            self.lost = not self.exited
            self.frames_lost = 0
            return self._result(True)
        self.points = self._maintain(frame, pts, strays, out)
        self.groups = np.minimum(groups, np.iinfo(np.int8).max).astype(np.int8)
        # Out of the frame, the flock holds what lies at the edge: never learnt from, and the
        # frame is lost until the hand is seen coming back (:meth:`_reenter`).
        if not self.exited and np.hypot(*(pf_centre - out)) < self.span / 2:
            self._learn(frame, on_hand, out)  # flock and particles agree
        self._moved_to(out)
        return self._result(self.exited)

    def _map(self, frame: np.ndarray, prev: np.ndarray, predicted: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """L on a region around the prediction and the particles, every ``scale``-th pixel;
        and its origin [frame px]."""
        H, W = frame.shape[:2]
        s = self.scale
        reach = self.p.search_factor * self.size
        lo = np.minimum(predicted - reach, self.pos.min(0) - self.size)
        hi = np.maximum(predicted + reach, self.pos.max(0) + self.size)
        # Bound the region (and the cost) when particles scatter: 2 x the search around the
        # prediction at most.
        lo = np.maximum(lo, predicted - 2 * reach)
        hi = np.minimum(hi, predicted + 2 * reach)
        x0, y0 = np.clip(np.floor(lo), 0, (W - s, H - s)).astype(int)
        x1, y1 = np.clip(np.ceil(hi), (x0 + s, y0 + s), (W, H)).astype(int)
        return (*self._maps(frame, prev, (x0, y0, x1, y1)), np.array([x0, y0], np.float64))

    def _likelihood(self, frame: np.ndarray, prev: np.ndarray, region,
                    floor: float | None = None) -> np.ndarray:
        return self._maps(frame, prev, region, floor)[0]

    def _maps(self, frame: np.ndarray, prev: np.ndarray, region, floor: float | None = None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """L on ``region`` (x0, y0, x1, y1), every ``scale``-th pixel, still skin weighing
        ``floor`` (``motion_floor`` by default) and ``face_floor`` on the face; and the skin
        and motion maps it is made of."""
        x0, y0, x1, y1 = region
        s = self.scale
        rgb, gray, before = (likelihood.every(im[y0:y1, x0:x1], s)
                             for im in (frame, self.gray, prev))
        skin = self.model.backproject(rgb).astype(np.float32) / 255.0
        moving = likelihood.motion_mask(gray, before, self.p.motion_threshold, self.spread)
        floor = self.p.motion_floor if floor is None else floor
        if self.face_region is not None:
            floor = likelihood.floor_map(skin.shape, floor, self.p.face_floor,
                                         (self.face_region - (x0, y0, x0, y0)) / s)
        return likelihood.weigh(skin, moving, floor), skin, moving

    def _face(self, box: np.ndarray | None) -> None:
        self.face_region = None if box is None else face.face_region(box, self.p.face_grow)

    def _to_map(self, xy: np.ndarray, origin: np.ndarray) -> np.ndarray:
        return (np.asarray(xy, np.float64).reshape(-1, 2) - origin) / self.scale

    def _particles(self, origin: np.ndarray, integrals: np.ndarray) -> np.ndarray:
        """One MSEPF step on the map known by its moment ``integrals``: drift, mean shift,
        weights, resampling. Returns the weighted mean [frame px]."""
        p, s = self.p, self.scale
        before = self.pos.copy()
        self.pos, self.pvel = particles.drift(self.pos, self.pvel, p.position_noise * self.span,
                                              p.velocity_noise * self.span, p.velocity_damping,
                                              self.rng)
        window = np.tile(self.size / s, (len(self.pos), 1))
        local, rho = likelihood.shift_on(integrals, self._to_map(self.pos, origin), window,
                                         p.mean_shift_iterations)
        self.pos = local * s + origin
        self.pvel = self.pos - before
        w = particles.weights(rho, p.likelihood_sharpness)
        estimate = w @ self.pos
        keep = particles.systematic_resample(w, self.rng)
        self.pos, self.pvel = self.pos[keep], self.pvel[keep]
        return estimate

    def _klt(self, prev: np.ndarray, predicted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        search = box_around(predicted, *(2 * self.size))
        x0, y0, x1, y1 = klt.roi(self.points, search, self.lk.win, self.gray.shape)
        return klt.track(prev[y0:y1, x0:x1], self.gray[y0:y1, x0:x1], self.points, (x0, y0),
                         self.lk, guess=self.vel)

    def _flock_estimate(self, pts: np.ndarray, ok: np.ndarray, integral: np.ndarray,
                        origin: np.ndarray, predicted: np.ndarray):
        """(hand group's median, points, labels, hand group, group medians), or None when
        too few features survive LK."""
        if ok.sum() < self.p.min_features:
            return None
        pts = flock.reseed_lost(pts, ok).astype(np.float64)
        alive = pts[: int(ok.sum())]
        labels = subflock.clusters(flock.distances(alive), self.p.link_factor * 2 * self.span)
        centres = subflock.group_centres(alive, labels)
        lik = likelihood.window_means(integral, self._to_map(centres, origin),
                                      self.size / (2 * self.scale))
        scores = subflock.group_scores(np.bincount(labels), lik, centres, predicted,
                                       self.p.gate_factor * 2 * self.span)
        hand = subflock.hand_group(scores)
        # The copies that fill the lost slots belong to no group yet: they are re-seeded.
        labels = np.concatenate([labels, np.full(len(pts) - len(alive), -1)])
        return centres[hand], pts, labels, hand, centres

    def _maintain(self, frame: np.ndarray, pts: np.ndarray, strays: np.ndarray,
                  out: np.ndarray) -> np.ndarray:
        """Re-seed strays (and lost slots) on skin around the output, relocate collisions,
        keep the flock within the box around the output."""
        H, W = frame.shape[:2]
        pts = np.asarray(pts, np.float64).copy()

        prob = lambda c: self.model.prob_at(frame, c)  # noqa: E731
        if strays.any():
            pts[strays] = flock.place_many(int(strays.sum()), out, tuple(self.size), prob,
                                           self.rng, (H, W))
        hit = flock.colliding(flock.distances(pts), self.p.xi_col)
        if len(hit):
            pts[hit] = flock.place_many(len(hit), out, tuple(self.size), prob, self.rng, (H, W))
        pts = flock.centre_in_box(pts, out, tuple(self.size / 2))
        return np.clip(pts, 0, (W - 1, H - 1)).astype(np.float32)

    def _recall_particles(self, out: np.ndarray) -> None:
        """Particles further than the gate from the output (the flock's) are brought back."""
        far = np.hypot(*(self.pos - out).T) > self.p.gate_factor * 2 * self.span
        self.pos[far] = out
        self.pvel[far] = self.vel

    def _learn(self, frame: np.ndarray, on_hand: np.ndarray, out: np.ndarray) -> None:
        """Blend in the colour of the pixels around the hand group's KLT-tracked features."""
        if self.frames % self.p.learn_every:
            return
        on_hand = on_hand[~face.inside(on_hand, self.face_region)]  # never the face's colour
        if len(on_hand) < self.p.min_features:
            return
        new = colour.learn_hue_sat_at(frame, on_hand, 2, box_around(out, *self.size))
        self.model = colour.blend(self.model, new, self.p.learn_rate)

    def _moved_to(self, out: np.ndarray) -> None:
        a = self.p.velocity_smoothing
        self.vel = a * self.vel + (1 - a) * (out - self.out)
        self.out = np.asarray(out, np.float64).copy()

    def _result(self, lost: bool) -> TrackResult:
        c = self.out
        return TrackResult((float(c[0]), float(c[1])), box_around(c, *self.size),
                           np.asarray(self.points, np.float32).copy(),
                           np.asarray(self.groups, np.int8).copy(), lost)

