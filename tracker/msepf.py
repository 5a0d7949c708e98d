"""Mean Shift Embedded Particle Filter (Shan, Tan, Wei, Pattern Recognition 40(7), 2007).

Only the paper's abstract is at hand, so the details are reconstructed the usual way; each
choice is a parameter:

* State per particle: window centre (x, y), velocity (vx, vy) [px/frame] and log-scale of the
  window (the start box's size times exp(log-scale)).
* Dynamics: constant velocity, damped by ``velocity_damping``, with Gaussian noise of
  ``position_noise`` x (w + h) / 2 on the centre, ``velocity_noise`` x (w + h) / 2 on the
  velocity and ``scale_noise`` on the log-scale. The default scale noise is 0 (the window keeps
  the start box's size): with mean-likelihood weights, a free scale shrinks onto the densest
  part of the hand (the palm) and biases the estimate away from the fingers.
* Likelihood map: the hue-saturation back-projection of the start box (skin colour, in [0, 1])
  fused with frame differencing, L = skin x (``motion_floor`` + (1 - motion_floor) x moving),
  where moving marks pixels whose grey level changed by more than ``motion_threshold``
  (dilated), as Shan et al. combine colour with a motion cue.
* Mean shift: ``mean_shift_iterations`` steps per particle toward the centroid of L in its
  window, all particles at once: integral images of L, xL and yL make each window sum four
  look-ups, so a step is O(1) per particle. L and its integrals come from one compiled pass
  over the region (:mod:`tracker.kernels.skin_motion`), bit for bit what the chain of OpenCV
  calls it replaces gives.
* Weight: exp(-``likelihood_sharpness`` x (1 - rho)), rho the mean of L in the particle's window
  after mean shift. Estimate: the weighted mean of the particles. Systematic resampling every
  frame. The particle's velocity becomes its displacement over the frame, mean shift included.
* Lost when the best window's rho falls below ``lost_below``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tracker import colour, kernels, particles
from tracker import shared_fields as sf
from tracker.api import Tracker, TrackResult
from tracker.likelihood import MOTION_DILATE, shift_on
from tracker.params import check, rng_field


@dataclass(frozen=True)
class MSEPFParams:
    """MSEPF as the HTFOA paper ran it (100 particles), with reconstructed details."""

    n_particles: int = sf.n_particles()
    mean_shift_iterations: int = sf.mean_shift_iterations()
    position_noise: float = sf.position_noise()
    velocity_noise: float = sf.velocity_noise()
    scale_noise: float = rng_field(0.0, 1.0, 0.0, "log-scale noise per frame (0: fixed size)")
    velocity_damping: float = sf.velocity_damping()
    motion_floor: float = sf.motion_floor()
    motion_threshold: float = sf.motion_threshold()
    likelihood_sharpness: float = sf.likelihood_sharpness()
    lost_below: float = sf.lost_below()
    seed: int = sf.seed()

    def __post_init__(self) -> None:
        check(self)


class MSEPF(Tracker):
    """Mean Shift Embedded Particle Filter. See the module docstring."""

    name = "msepf"

    def __init__(self, params: MSEPFParams | None = None) -> None:
        super().__init__()
        self.p = params or MSEPFParams()

    def _init(self, frame: np.ndarray, box) -> TrackResult:
        p = self.p
        self.rng = np.random.default_rng(p.seed)
        x, y, w, h = box
        self.base = np.array([w, h], np.float64)
        self.spread = (w + h) / 2
        self.model = colour.learn_hue_sat(frame, box)
        self.table = kernels.load("skin_motion").skin_table(self.model)
        n = p.n_particles
        self.pos = np.tile([x + w / 2, y + h / 2], (n, 1)).astype(np.float64)
        self.vel = np.zeros((n, 2))
        self.logs = np.zeros(n)
        self.prev_gray = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        self.estimate = self.pos[0].copy()
        self.size = self.base.copy()
        return self._result(False)

    def _update(self, frame: np.ndarray) -> TrackResult:
        p, rng = self.p, self.rng
        n = p.n_particles
        before = self.pos.copy()
        self.pos, self.vel = particles.drift(self.pos, self.vel, p.position_noise * self.spread,
                                             p.velocity_noise * self.spread, p.velocity_damping,
                                             rng)
        self.logs += rng.normal(0, p.scale_noise, n)
        size = self.base[None] * np.exp(self.logs)[:, None]
        H, W = frame.shape[:2]
        self.pos = np.clip(self.pos, 0, (W - 1, H - 1))
        # The likelihood map over the region the windows can reach.
        margin = size.max(0)
        x0, y0 = np.maximum(np.floor(self.pos.min(0) - margin), 0).astype(int)
        x1, y1 = np.minimum(np.ceil(self.pos.max(0) + margin), (W, H)).astype(int)
        gray = cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)
        integrals = self._integrals(frame[y0:y1, x0:x1], gray[y0:y1, x0:x1],
                                    self.prev_gray[y0:y1, x0:x1])
        self.prev_gray = gray
        local, rho = shift_on(integrals, self.pos - (x0, y0), size, p.mean_shift_iterations)
        self.pos = local + (x0, y0)
        self.vel = self.pos - before
        weights = particles.weights(rho, p.likelihood_sharpness)
        self.estimate = weights @ self.pos
        self.size = weights @ size
        lost = bool(rho.max() < p.lost_below)
        keep = particles.systematic_resample(weights, rng)
        self.pos, self.vel, self.logs = self.pos[keep], self.vel[keep], self.logs[keep]
        return self._result(lost)

    def _integrals(self, rgb: np.ndarray, gray: np.ndarray, prev: np.ndarray) -> np.ndarray:
        """The moment integrals of L (:func:`tracker.likelihood.skin_motion`) on a region."""
        hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
        return kernels.load("skin_motion").moments(
            hsv, gray, prev, self.table, self.p.motion_threshold, self.p.motion_floor,
            len(MOTION_DILATE) // 2)

    def _result(self, lost: bool) -> TrackResult:
        c = self.estimate
        w, h = self.size
        return TrackResult((float(c[0]), float(c[1])),
                           (float(c[0] - w / 2), float(c[1] - h / 2), float(w), float(h)),
                           self.pos.astype(np.float32), np.zeros(len(self.pos), np.int8), lost)
