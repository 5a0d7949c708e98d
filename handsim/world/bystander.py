"""A person walking across the room behind the user: where they are in each frame.

The walker keeps one speed along a line parallel to the image plane at their depth, and their
body dips and rises twice a stride (the centre of mass's vertical excursion in walking). From
where the second person stands in the first frame they walk out of view; after a short pause
the next walker enters at either edge, crosses and leaves, and so on: several passers-by in a
few seconds, as in the real close-up clip with people moving behind the user (issue 26: more
than one person passes in its 8 s). Places are metres on the walker's line from the view's
centre, + right; the renderer maps them to pixels with the camera's scale at that depth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Walk ratio: step length over cadence [m per (step/min)] of adults at their chosen speeds,
#: nearly the same at every speed (Sekiya & Nagasaki 1998: 0.0064 for men), so that
#: cadence = sqrt(speed / ratio).
WALK_RATIO_M_MIN = 0.0064
#: The centre of mass's vertical excursion, peak to peak [m], at two walking speeds [m/s]
#: (Orendurff et al. 2004, treadmill walking: 2.7 cm at 0.7 m/s, 4.8 cm at 1.6 m/s); linear
#: between and beyond them, and falling linearly to nothing toward standstill.
BOB_AT_SPEED = ((0.7, 0.027), (1.6, 0.048))
#: The pause off view between one walker leaving and the next entering [s]: a few seconds,
#: so that more than one passes in an 8-s clip.
PAUSE_S = (0.5, 3.0)


@dataclass(frozen=True)
class Walk:
    """The walker in each frame: place, height, velocity (NaN places while off view)."""

    x_m: np.ndarray  # (frames,) the anchor (face centre) [m] from the view's centre, + right
    lift_m: np.ndarray  # (frames,) height against standing [m], + up (<= 0: walking dips)
    vx_mps: np.ndarray  # (frames,) horizontal velocity [m/s]

    def seen(self, frame: int) -> bool:
        """Whether a walker is on their line in view (or entering or leaving) at ``frame``."""
        return bool(np.isfinite(self.x_m[min(frame, len(self.x_m) - 1)]))


def cadence_hz(speed_mps: float) -> float:
    """Steps per second at ``speed_mps`` (the walk ratio's cadence)."""
    return math.sqrt(speed_mps * 60.0 / WALK_RATIO_M_MIN) / 60.0


def bob_m(speed_mps: float) -> float:
    """The body's vertical excursion in walking, peak to peak [m], at ``speed_mps``."""
    (v0, b0), (v1, b1) = BOB_AT_SPEED
    if speed_mps <= v0:
        return b0 * speed_mps / v0
    return b0 + (b1 - b0) * (speed_mps - v0) / (v1 - v0)


def plan_walk(speed_mps: float, frames: int, fps: float, start_m: float, half_view_m: float,
              extent_m: tuple[float, float], rng: np.random.Generator) -> Walk:
    """Where the walkers are in each of ``frames`` frames.

    ``start_m``: where the first stands at frame 0; ``half_view_m``: half the view's width on
    the walker's line; ``extent_m``: the body's reach (left, right) of its anchor [m], so that
    walkers enter and leave wholly out of view. ``rng`` draws each walker's direction, gait
    phase and the pauses. At speed 0 the person stands at ``start_m``.
    """
    x = np.full(frames, np.nan)
    lift, vx = np.zeros(frames), np.zeros(frames)
    if speed_mps <= 0:
        x[:] = start_m
        return Walk(x, lift, vx)
    step_m = speed_mps / fps
    omega = 2 * math.pi * cadence_hz(speed_mps)  # [rad/s]: one dip per step
    depth = bob_m(speed_mps)
    left, right = extent_m
    k, place = 0, start_m
    while k < frames:
        d = 1 if rng.random() < 0.5 else -1  # +1: walking right
        if math.isnan(place):  # a new walker enters at the edge behind them
            place = -(half_view_m + right) if d > 0 else half_view_m + left
        leave = half_view_m + left if d > 0 else -(half_view_m + right)
        n = min(int(math.floor((leave - place) * d / step_m)) + 1, frames - k)
        t = np.arange(n) / fps
        phase = rng.uniform(0, 2 * math.pi)
        seg = slice(k, k + n)
        x[seg] = place + d * speed_mps * t
        vx[seg] = d * speed_mps
        # Highest (standing height) at mid-stance, lowest between steps.
        lift[seg] = -depth / 2 * (1 - np.cos(omega * t + phase))
        k += n + int(round(rng.uniform(*PAUSE_S) * fps))
        place = math.nan
    return Walk(x, lift, vx)
