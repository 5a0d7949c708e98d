"""Where the user's other hand goes: a plan around the target hand's own path.

The other hand rests in the lap, below the frame, and is raised into view for a share of the
clip (``other_motion.in_view``, in one stretch). Raised, it rests before the chest and between
rests crosses over the target to its far side and back, meets it (stays with
it as it moves: a clasp, counting on fingers) or rises before the face. Every move is a
minimum-jerk one (:func:`handsim.world.trajectory.min_jerk`) toward an anchor that may itself
move (the target), so the hands meet wherever the target is. Each crossing or meeting draws
whether the other hand passes in front of the target or behind it (``other_motion.front``).
Positions are metres in the hand plane; everything is drawn from the episode's ``rng``.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from handsim.world import trajectory
from handsim.world.hand_dimensions import HAND_CENTRE_FROM_WRIST, KNUCKLE_SPAN
from handsim.world.hand_drive import HandDrive
from handsim.world.mirror import mirror_angles, mirror_points, mirrored_layout
from handsim.world.reach import clear_of_pivot, unit, within_reach
from handsim.world.rig import Rig
from handsim.world.scenario import Motion, Scenario
from handsim.world.settings import OTHER_KINDS, OtherMotion
from handsim.world.trajectory import MIN_JERK_PEAK, min_jerk

#: The other hand's places about the face [m, hand plane, x toward its own side, y up]: resting
#: before the chest (its elbow at its side, the forearm across the body, as signers' rest), and
#: before the face beside its edge (a 0.15 m wide face); lowered, its centre is this many hand
#: lengths below the frame's bottom edge.
OTHER_HOME_M, OTHER_FACE_M, LAP_BELOW_L = (0.06, -0.30), (0.11, -0.02), 0.7
#: The other hand's palm direction [deg, counter-clockwise from the body's centre side]: up
#: and inward, as a hand rests before the chest or rises from it (a right hand's 90 is up).
OTHER_ROLL_DEG = 55.0
#: Resting, the other hand drifts this share of the way toward the target as it moves (the
#: hands work together). At 0.3 the two-hand suite's statistics lie inside the real two-hand
#: clips' ranges (``handtrack fidelity``; docs/fidelity.md), the hands' centres 3.5 hand widths
#: apart (median; real 3.1-3.5).
FOLLOW_SHARE = 0.3
#: Peak speed of the rise from the lap and the fall back [m/s]: quick, whatever the gesture's
#: speed (the real two-hand clips' hands come up and drop in a fast, blurred move).
RAISE_MPS = (0.6, 1.2)
#: Beyond the target a crossing hand ends up this far past it [hand widths].
CROSS_PAST_HW = 1.6
#: How long the other hand stays at a move's end [s]: past the target, with it, before the face.
HOLD_S = {"cross": (0.2, 0.8), "meet": (0.6, 2.0), "face": (0.8, 2.0)}
#: The drawable kinds a "mixed" plan chooses among.
EVENT_KINDS = tuple(k for k in OTHER_KINDS if k not in ("mixed", "replay"))
#: Peak speed of a move spreads this much about the drawn or given speed (relative).
SPEED_SPREAD = 0.1


@dataclass(frozen=True)
class Places:
    """Where the other hand rests [m, hand plane]: each an (n, 2) track or a (2,) point."""

    chest: np.ndarray  # held still before the chest (``scene.other_hand = "still"``)
    home: np.ndarray  # raised and resting: before the chest, drifting with the target
    lap: np.ndarray  # lowered, below the frame
    face: np.ndarray  # before the face, beside its edge
    side: float = 1.0  # +1: the other hand is the left one, on the image's right (+x); -1


@dataclass(frozen=True)
class OtherPlan:
    """The other hand's centre at every sub-step, and whether it is in front of the target."""

    centre: np.ndarray  # (n, 2) [m]
    front: np.ndarray  # (n,) bool


def _at(anchor: np.ndarray, index: np.ndarray) -> np.ndarray:
    return anchor[index] if anchor.ndim == 2 else np.broadcast_to(anchor, (len(index), 2))


def _point(anchor: np.ndarray, i: int) -> np.ndarray:
    return anchor[min(i, len(anchor) - 1)] if anchor.ndim == 2 else anchor


class _Timeline:
    """Segments (start sample, length in samples, from-anchor, to-anchor) laid end to end."""

    def __init__(self, n: int, dt: float, start: np.ndarray) -> None:
        self.n, self.dt = n, dt
        self.segments: list[tuple[int, int, np.ndarray, np.ndarray]] = []
        self.at, self.anchor = 0, start
        self.front = np.zeros(n, bool)

    def hold(self, seconds: float) -> None:
        self.move(self.anchor, seconds)

    def move(self, to: np.ndarray, seconds: float) -> None:
        length = max(1, int(round(seconds / self.dt)))
        self.segments.append((self.at, length, self.anchor, to))
        self.at, self.anchor = self.at + length, to

    def move_at(self, to: np.ndarray, speed: float) -> None:
        """A move whose length follows from the distance (at its start) and the peak speed."""
        i = min(self.at, self.n - 1)
        dist = float(np.hypot(*(_point(to, i) - _point(self.anchor, i))))
        self.move(to, MIN_JERK_PEAK * dist / speed)

    def set_front(self, front: bool) -> None:
        self.front[min(self.at, self.n):] = front

    def centre(self) -> np.ndarray:
        out = np.empty((self.n, 2))
        for start, length, a, b in self.segments:
            index = np.arange(start, min(start + length, self.n))
            if len(index) == 0:
                break
            tau = (index - start + 1) / length
            pa, pb = _at(a, index), _at(b, index)
            out[index] = pa + (pb - pa) * min_jerk(tau)[:, None]
        if self.at < self.n:
            rest = np.arange(self.at, self.n)
            out[rest] = _at(self.anchor, rest)
        return out


def other_hand_plan(motion: OtherMotion, still: bool, target: np.ndarray, places: Places,
                    hand_width_m: float, speed_mps: tuple[float, float], dt: float,
                    rng: np.random.Generator) -> OtherPlan:
    """The other hand's plan over the ``len(target)`` sub-steps of ``dt`` [s].

    ``target``: (n, 2) the target hand's centre [m]; ``still``: held at home all the clip
    (``scene.other_hand = "still"``); ``speed_mps``: the range peak speeds are drawn from
    (``other_motion.speed_mps`` overrides it).
    """
    n = len(target)
    if still:
        line = _Timeline(n, dt, places.chest)
        return OtherPlan(line.centre(), line.front)
    if motion.speed_mps is not None:
        speed_mps = (motion.speed_mps * (1 - SPEED_SPREAD), motion.speed_mps * (1 + SPEED_SPREAD))
    total = n * dt
    if motion.in_view == 0:  # never raised
        line = _Timeline(n, dt, places.lap)
        return OtherPlan(line.centre(), line.front)
    line = _Timeline(n, dt, places.home if motion.in_view >= 1 else places.lap)
    fall_at = math.inf  # when the hand starts back down to the lap [s]
    if motion.in_view < 1:
        raised = motion.in_view * total  # from the start of the rise to the end of the fall
        start = rng.uniform(0, total - raised)
        fall = rng.uniform(*RAISE_MPS)
        line.hold(start)
        line.move_at(places.home, rng.uniform(*RAISE_MPS))
        fall_at = start + raised - _move_s(line, places.home, places.lap, fall)
    while line.at < n:
        pause = rng.uniform(*motion.pause_s)
        kind = motion.kind if motion.kind != "mixed" else EVENT_KINDS[int(rng.integers(
            len(EVENT_KINDS)))]
        speed = rng.uniform(*speed_mps)
        if line.at * dt + pause + _event_s(line, kind, target, places, speed) > fall_at:
            break  # no time left for it: rest until the fall
        line.hold(pause)
        _event(line, kind, motion, target, places, hand_width_m, speed, rng)
    if motion.in_view < 1:
        line.hold(max(fall_at - line.at * dt, 0.0))
        line.move_at(places.lap, fall)
    return OtherPlan(line.centre(), line.front)


def _move_s(line: _Timeline, a: np.ndarray, b: np.ndarray, speed: float) -> float:
    """How long a move from ``a`` to ``b`` (as they are now) takes at peak ``speed`` [s]."""
    i = min(line.at, line.n - 1)
    return MIN_JERK_PEAK * float(np.hypot(*(_point(b, i) - _point(a, i)))) / speed


def _event_s(line: _Timeline, kind: str, target: np.ndarray, places: Places,
             speed: float) -> float:
    """How long one event takes [s]: its moves out and back and its longest hold."""
    to = places.face if kind == "face" else target
    return 2 * _move_s(line, places.home, to, speed) + HOLD_S[kind][1]


def own_stream(rng: np.random.Generator) -> np.random.Generator:
    """A generator for the other hand's draws, seeded from ``rng``'s state without drawing
    from it: the room, the noise and all else drawn after it are the same with the other hand
    or without it, whatever its settings."""
    state = json.dumps(rng.bit_generator.state, sort_keys=True, default=str)
    digest = hashlib.sha256(state.encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:16], "little"))


def _event(line: _Timeline, kind: str, motion: OtherMotion, target: np.ndarray, places: Places,
           hw: float, speed: float, rng: np.random.Generator) -> None:
    """One crossing, meeting or rise before the face, and the way back home."""
    if kind == "face":
        line.move_at(places.face, speed)
    else:
        # Across the body, level with the target: a crossing ends past it on the body's other
        # side (the arms cross), a meeting beside it on the other hand's own side.
        u = np.array([-places.side, 0.0])
        line.set_front(bool(rng.random() < motion.front))
        if kind == "cross":
            to = target + (u * CROSS_PAST_HW + (0.0, motion.gap_hw * rng.choice((-1, 1)))) * hw
        else:  # beside it, on its own side
            to = target - u * motion.gap_hw * hw
        line.move_at(to, speed)
    line.hold(rng.uniform(*HOLD_S[kind]))
    line.move_at(places.home, speed)


def other_hand_drive(scenario: Scenario, target: np.ndarray, face: np.ndarray, bottom_y: float,
                     base, reach: tuple[float, float], axis: float, mirrored: bool, fps: float,
                     substeps: int, rng: np.random.Generator):
    """The other hand's :class:`~handsim.world.hand_drive.HandDrive`, its arm's layout (a
    :class:`~handsim.world.scene.Layout`, mirrored for the left arm) and whether it is in front
    of the target at each sub-step.

    ``target``: (n, 2) the target's centre [m] at each sub-step; ``face``: the face's centre
    ((2,) or (n, 2)); ``bottom_y``: the frame's bottom edge in the hand plane [m]; ``base``: the
    layout the arm is seated from; ``reach``: the (near, far) distances its wrist keeps from
    the pivot; ``mirrored``: the other hand is the left one, its rig reflected about ``axis``.
    """
    L, n, dt = scenario.person.hand_length_m, len(target), 1.0 / (fps * substeps)
    side = 1.0 if mirrored else -1.0  # the left hand shows on the image's right (+x)
    chest = face + (side * OTHER_HOME_M[0], OTHER_HOME_M[1])
    places = Places(chest=chest, home=chest + FOLLOW_SHARE * (target - chest),
                    lap=np.stack(np.broadcast_arrays(face[..., 0] + side * OTHER_HOME_M[0],
                                                     bottom_y - LAP_BELOW_L * L), -1),
                    face=face + (side * OTHER_FACE_M[0], OTHER_FACE_M[1]), side=side)
    motion = scenario.other_motion or OtherMotion()
    plan = other_hand_plan(motion, scenario.scene.other_hand == "still", target, places,
                           KNUCKLE_SPAN * L, scenario.motion.speed_range_mps, dt, rng)
    # In its rig's frame (a right arm's): the fingers up and toward the body's centre, along
    # the forearm as it lies across the chest, with the target's natural wobble.
    own_roll = trajectory.hand_roll(n, dt, rng) + math.radians(OTHER_ROLL_DEG) - math.pi / 2
    wrist = plan.centre - HAND_CENTRE_FROM_WRIST * L * unit(
        mirror_angles(own_roll) if mirrored else own_roll)
    if mirrored:
        wrist = mirror_points(wrist, axis)
    # Resting close to its armpit, the hand lies across the body (not pushed out any way).
    wrist = within_reach(clear_of_pivot(wrist, base.pivot_hand_m, reach[0]), base.pivot_hand_m,
                         *reach)
    postures = trajectory.posture_schedule(
        Motion(posture=motion.posture, posture_change=motion.posture_change), scenario.frames,
        fps, rng)
    rig = Rig(L, base.pivot_hand_m, wrist[0], float(own_roll[0]), fps, substeps)
    drive = HandDrive(rig, wrist, own_roll, postures, None, axis if mirrored else None)
    return drive, mirrored_layout(base, axis) if mirrored else base, plan.front
