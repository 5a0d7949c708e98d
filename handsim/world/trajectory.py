"""Where the hand goes: hand-centre paths, hand roll, posture schedules and head sway.

Paths are waypoints joined by minimum-jerk segments (Flash & Hogan 1985: the speed profile of a
human reaching movement), each reaching a peak speed drawn from the scenario's speed band (a
minimum-jerk move peaks at 1.875 times its average speed), with holds between them.
Everything is sampled once per physics sub-step, for the whole clip, from the environment's
``rng``. Positions are metres in the hand plane, relative to the face centre
projected into that plane (x to the image's right, y up).
"""

from __future__ import annotations

import math

import numpy as np

from handsim.world.posture import POSTURES
from handsim.world.scenario import Motion

#: Half-extents of the face [m] that waypoints are placed around (a 0.15 x 0.22 m face).
FACE_HALF_W, FACE_HALF_H = 0.075, 0.11
#: Hand beside the face at rest: x offsets of the left (user's right) and right positions [m].
SIDE_LEFT_X, SIDE_RIGHT_X = -0.21, 0.18
#: Opening hold so a tracker can start on a still, fully visible hand, as HandVu's detector [s].
OPENING_HOLD_S = (0.6, 1.2)
#: Around the face: the circle's radius in face half-sizes, drawn from [RADIUS_MIN, RADIUS_MAX]
#: (its edge over the face); free gestures: the share of waypoints over the face.
RADIUS_MIN, RADIUS_MAX, FREE_OVER_FACE = 0.7, 1.05, 0.33
#: Pauses at the waypoints [s]: quick gestures pause briefly, slow ones linger.
PAUSE_S = {"slow": (0.3, 1.0), "quick": (0.1, 0.35)}
#: Hand roll wobble: amplitude [rad] and periods [s] of two sinusoids.
ROLL_AMPLITUDE = (0.12, 0.05)
ROLL_PERIOD_S = (3.7, 1.3)
#: Head sway (breathing, posture): amplitude [m] in x and y, frequency band [Hz].
SWAY_AMPLITUDE_M = (0.004, 0.003)
SWAY_HZ = (0.12, 0.45)


#: Peak over average speed of a minimum-jerk move: s'(1/2) = 30/16.
MIN_JERK_PEAK = 1.875


def min_jerk(tau: np.ndarray) -> np.ndarray:
    """Minimum-jerk position profile s(tau) on [0, 1]: 10 tau^3 - 15 tau^4 + 6 tau^5."""
    tau = np.clip(tau, 0.0, 1.0)
    return tau**3 * (10 - 15 * tau + 6 * tau**2)


def waypoints(kind: str, rng: np.random.Generator, count: int,
              face_crossing: float | None = None) -> np.ndarray:
    """(count, 2) hand-centre waypoints relative to the face centre; the first is the start.

    ``face_crossing`` c in [0, 1] (None: 1) says how far the path goes over the face: across
    the face, the far turning point lies a share c of the way from the near side to the far
    one (c = 0: the hand stays beside the face; 1: straight through); around it, the circle's
    radius grows by (RADIUS_MAX - RADIUS_MIN) * (1 - c) (0: clear of the face); free gestures
    put a share FREE_OVER_FACE * c of their waypoints over the face.
    """
    c = 1.0 if face_crossing is None else face_crossing
    start = np.array([SIDE_LEFT_X + rng.uniform(-0.02, 0.01), rng.uniform(-0.06, 0.0)])
    pts = [start]
    if kind == "across_face":  # Figure 1: across the face and back, repeatedly
        far = SIDE_RIGHT_X if c == 1 else SIDE_LEFT_X + c * (SIDE_RIGHT_X - SIDE_LEFT_X)
        for i in range(1, count):
            x = (far if i % 2 else SIDE_LEFT_X) + rng.uniform(-0.03, 0.03)
            pts.append(np.array([x, rng.uniform(-0.07, 0.03)]))
    elif kind == "around_face":  # Figure 2: circling the face, now and then over its edge
        theta, direction = math.pi, -1.0
        grow = (RADIUS_MAX - RADIUS_MIN) * (1 - c)
        for _ in range(1, count):
            if rng.random() < 0.15:
                direction = -direction
            theta += direction * rng.uniform(0.6, 1.3)
            r = rng.uniform(RADIUS_MIN + grow, RADIUS_MAX + grow)
            pts.append(np.array([0.19 * r * math.cos(theta), -0.02 + 0.2 * r * math.sin(theta)]))
    else:  # free gestures in front of the upper body, a third of them over the face
        for _ in range(1, count):
            if rng.random() < FREE_OVER_FACE * c:
                pts.append(rng.uniform([-FACE_HALF_W, -FACE_HALF_H], [FACE_HALF_W, FACE_HALF_H]))
            else:
                pts.append(rng.uniform([-0.27, -0.24], [0.22, 0.08]))
    return np.array(pts)


def hand_path(motion: Motion, n_samples: int, dt: float, rng: np.random.Generator) -> np.ndarray:
    """(n_samples, 2) hand-centre positions at times k * dt, holds and min-jerk moves."""
    duration = n_samples * dt
    pause = PAUSE_S[motion.speed_class] if motion.pause_s is None else motion.pause_s
    lo, hi = motion.speed_range_mps
    count = max(4, int(duration * hi / 0.15) + 4)  # enough waypoints to fill the clip
    pts = waypoints(motion.kind, rng, count, motion.face_crossing)
    # Segments alternate hold (p -> p) and move (p -> q); the first is the opening hold.
    starts, ends, durations = [pts[0]], [pts[0]], [rng.uniform(*OPENING_HOLD_S)]
    for p, q in zip(pts[:-1], pts[1:], strict=True):
        starts.append(p)
        ends.append(q)
        durations.append(MIN_JERK_PEAK * float(np.hypot(*(q - p))) / rng.uniform(lo, hi))
        starts.append(q)
        ends.append(q)
        durations.append(rng.uniform(*pause))
        if sum(durations) > duration:
            break
    t0 = np.concatenate([[0.0], np.cumsum(durations)[:-1]])
    t = np.arange(n_samples) * dt
    seg = np.clip(np.searchsorted(t0, t, side="right") - 1, 0, len(t0) - 1)
    tau = (t - t0[seg]) / np.asarray(durations)[seg]
    s = min_jerk(tau)[:, None]
    a, b = np.asarray(starts)[seg], np.asarray(ends)[seg]
    return a + (b - a) * s


def hand_roll(n_samples: int, dt: float, rng: np.random.Generator) -> np.ndarray:
    """(n_samples,) palm angle [rad]: upright (pi/2) with a slow natural wobble."""
    t = np.arange(n_samples) * dt
    roll = np.full(n_samples, math.pi / 2)
    for amp, period in zip(ROLL_AMPLITUDE, ROLL_PERIOD_S, strict=True):
        roll += amp * np.sin(2 * math.pi * t / period + rng.uniform(0, 2 * math.pi))
    return roll


def posture_schedule(motion: Motion, frames: int, fps: float,
                     rng: np.random.Generator) -> list[tuple[int, str]]:
    """(first frame, posture) pairs: one posture, or a change every ``posture_interval_s``."""
    schedule = [(0, motion.posture)]
    if not motion.posture_change:
        return schedule
    names = list(POSTURES)
    frame = int(rng.uniform(*OPENING_HOLD_S) * fps) + int(rng.uniform(*motion.posture_interval_s)
                                                          * fps)
    while frame < frames:
        current = schedule[-1][1]
        schedule.append((frame, str(rng.choice([n for n in names if n != current]))))
        frame += max(1, int(rng.uniform(*motion.posture_interval_s) * fps))
    return schedule


def head_sway(frames: int, fps: float, rng: np.random.Generator) -> np.ndarray:
    """(frames, 2) head offset [m]: a sum of two slow sinusoids per axis."""
    t = np.arange(frames) / fps
    out = np.zeros((frames, 2))
    for axis in range(2):
        for _ in range(2):
            hz = rng.uniform(*SWAY_HZ)
            out[:, axis] += SWAY_AMPLITUDE_M[axis] / 2 * np.sin(
                2 * math.pi * hz * t + rng.uniform(0, 2 * math.pi))
    return out
