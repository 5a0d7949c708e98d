"""A replayed motion (``motion.kind = "replay"``): a path given frame by frame, as a twin of a real
clip gives it, resampled to the physics sub-steps.

Frame k's sub-steps run from frame k-1 to frame k, so the rig ends frame k where the path puts
the wrist at frame k (the pymunk arm still moves it there, so the blur comes from real motion).
Angles are unwrapped before they are interpolated, so a palm turning past 180 deg turns the short
way.
"""

from __future__ import annotations

import numpy as np

from handsim.world import trajectory
from handsim.world.posture import CURL_ENDS, POSTURES
from handsim.world.rig import WRIST_LIMIT_DEG
from handsim.world.scenario import Motion


def _at_substeps(values: np.ndarray, n: int, substeps: int) -> np.ndarray:
    """(n, ...) ``values`` (one per frame) linearly interpolated at each of ``n`` sub-steps."""
    t = np.clip((np.arange(n) + 1) / substeps - 1, 0, len(values) - 1)
    k = np.arange(len(values))
    flat = values.reshape(len(values), -1)
    out = np.stack([np.interp(t, k, flat[:, c]) for c in range(flat.shape[1])], 1)
    return out.reshape((n, *values.shape[1:]))


def wrist_and_roll(motion: Motion, n: int, substeps: int, dt: float, rng: np.random.Generator
                   ) -> tuple[np.ndarray, np.ndarray]:
    """(n, 2) wrist positions [px] and (n,) palm angles [rad, y up] at each sub-step: the path's,
    and its ``roll_deg`` or, without one, the drawn wobble about upright."""
    wrist = _at_substeps(np.asarray(motion.path, np.float64), n, substeps)
    if motion.roll_deg is None:
        return wrist, trajectory.hand_roll(n, dt, rng)
    roll = np.unwrap(np.radians(np.asarray(motion.roll_deg, np.float64)))
    return wrist, _at_substeps(roll, n, substeps)


def posture_curls() -> dict[str, np.ndarray]:
    """Each named posture as five curls (thumb, index, middle, ring, little): how far its
    summed flexions go from the open hand's to the fist's."""
    lo, hi, tucked = (POSTURES[name] for name in CURL_ENDS)
    out = {}
    for name, p in POSTURES.items():
        fingers = (np.sum(p.flexion, 1) - np.sum(lo.flexion, 1)) / (
            np.sum(hi.flexion, 1) - np.sum(lo.flexion, 1))
        thumb = (np.sum(p.thumb) - np.sum(lo.thumb)) / (np.sum(tucked.thumb) - np.sum(lo.thumb))
        out[name] = np.clip(np.r_[thumb, fingers], 0.0, 1.0)
    return out


def posture_names(curl) -> list[tuple[int, str]]:
    """(frame, posture) for every frame of fitted ``curl``s: the named posture nearest in curl
    (what ``info["posture"]`` reports)."""
    named = posture_curls()
    names = list(named)
    table = np.stack([named[k] for k in names])
    c = np.asarray(curl, np.float64)
    nearest = np.argmin(((c[:, None, 1:] - table[None, :, 1:]) ** 2).sum(-1), axis=1)
    return [(k, names[int(j)]) for k, j in enumerate(nearest)]




#: The finger drives' natural frequency [Hz] under measured curls: a real clip's curls already
#: move as fast as its fingers did, so the drives follow them within a frame or two at 30 fps
#: (a scripted posture change's drives, at FINGER_HZ, take 0.2-0.4 s).
CURL_HZ = 12.0
#: Where a replay's arm may pivot: a grid this many steps a side over the region from
#: PIVOT_SPAN[0] to PIVOT_SPAN[1] arm reaches around the path's centre.
PIVOT_GRID, PIVOT_SPAN = 41, (-1.0, 1.0)


def reaching_pivot(wrist: np.ndarray, default: np.ndarray, near: float, far: float,
                   roll: np.ndarray | None = None, arm: tuple[float, float] | None = None
                   ) -> np.ndarray:
    """The arm's pivot [m] from which the two-link arm reaches the most of the ``wrist`` path
    (within ``near`` to ``far`` of it) and, given the palm's ``roll`` [rad] there and the
    ``arm``'s (upper, forearm) lengths [m], bends the wrist within its limit
    (:data:`~handsim.world.rig.WRIST_LIMIT_DEG`, the elbow placed as the rig places it),
    nearest ``default`` (the body model's) among the best, and never above the path's lowest
    point: a real arm comes up from below."""
    step = max(len(wrist) // 400, 1)
    pts = wrist[::step]
    centre = np.median(pts, axis=0)
    steps = np.linspace(*PIVOT_SPAN, PIVOT_GRID) * far
    gx, gy = np.meshgrid(centre[0] + steps, centre[1] + steps)
    cand = np.stack([gx.ravel(), gy.ravel()], 1)
    cand = np.vstack([default[None], cand[cand[:, 1] <= pts[:, 1].min()]])
    d = np.hypot(*(pts[None, :, :] - cand[:, None, :]).transpose(2, 0, 1))
    missed = (d < near) | (d > far)
    if roll is not None and arm is not None:
        missed |= _bent_too_far(cand, pts, roll[::step], *arm)
    missed = np.count_nonzero(missed, axis=1)
    best = np.flatnonzero(missed == missed.min())
    return cand[best[np.argmin(np.hypot(*(cand[best] - default).T))]]


def _bent_too_far(pivots: np.ndarray, wrist: np.ndarray, roll: np.ndarray, upper: float,
                  fore: float) -> np.ndarray:
    """(C, P) whether the arm from each of ``pivots`` (C, 2) to each ``wrist`` (P, 2), its
    elbow out and below as :func:`~handsim.world.rig._elbow_ik` puts it, bends the wrist past
    WRIST_LIMIT_DEG to give the palm its ``roll`` (P,) [rad]."""
    d = wrist[None] - pivots[:, None]
    dist = np.clip(np.hypot(d[..., 0], d[..., 1]), 1e-6, (upper + fore) * 0.999)
    along = (upper**2 - fore**2 + dist**2) / (2 * dist)
    across = np.sqrt(np.clip(upper**2 - along**2, 0.0, None))
    u = d / dist[..., None]
    elbow = pivots[:, None] + along[..., None] * u + across[..., None] * np.stack(
        [-u[..., 1], u[..., 0]], -1)
    forearm = np.arctan2(wrist[None, :, 1] - elbow[..., 1], wrist[None, :, 0] - elbow[..., 0])
    bend = (roll[None] - forearm + np.pi) % (2 * np.pi) - np.pi
    return np.abs(bend) > np.radians(WRIST_LIMIT_DEG)
