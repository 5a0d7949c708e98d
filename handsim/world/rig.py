"""The articulated right arm and hand, simulated with pymunk.

Upper arm, forearm and palm move in the image plane (a fronto-parallel plane in front of the user;
lengths are as projected there). The wrist follows the trajectory target through a damped spring
to a kinematic driver body, and a damped rotary spring gives the hand its roll. The thumb's three
segments move in the image plane too (seen palm-on, the thumb flexes across the palm). Each
finger has an in-plane abduction body ("ray") on the palm and a chain of three phalanges that
flexes in the finger's own sagittal plane; that chain is simulated in the same space, pivoted on
the static body away from the arm, and the renderer foreshortens the finger by the cosine of its
accumulated flexion. All joints are pivots with rotary limits, driven to posture targets by damped
rotary springs tuned by natural frequency, so posture changes take a realistic ~0.2-0.4 s. One
ShapeFilter group switches self-collision off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from handsim.world.hand_dimensions import (
    FINGER_LENS,
    FINGER_WIDTHS,
    FOREARM,
    FOREARM_WIDTHS,
    KNUCKLES,
    PALM_HALF_WIDTH,
    PALM_LEN,
    PALM_OUTLINE,
    THUMB_BASE,
    THUMB_LENS,
    THUMB_REST_DEG,
    THUMB_WIDTH,
    UPPER_ARM,
)

#: Joint limits [deg] (abduction x4, MCP/PIP/DIP x4, thumb CMC/MCP/IP).
LIMITS_DEG = (
    [(-25, 25)] * 4 + [(-20, 95), (-5, 115), (-5, 85)] * 4 + [(-30, 65), (-12, 55), (-15, 80)]
)
N_JOINTS = len(LIMITS_DEG)
#: Natural frequency [Hz] and damping ratio of the finger drives, and of the arm drive.
FINGER_HZ, FINGER_ZETA = 3.5, 0.8
ARM_HZ, ARM_ZETA, ROLL_HZ = 6.0, 0.85, 5.0
ELBOW_LIMIT_DEG = (-172.0, -8.0)  # forearm angle minus upper-arm angle: elbow out and down
#: Palmar flexion and extension of a real wrist reach ~80 and ~70 deg; signers' hands hang
#: 70-90 deg off the forearm (two_hands clips).
WRIST_LIMIT_DEG = 80.0
SEGMENT_DENSITY = 1000.0  # kg/m^3 of water, for segment masses (bodies ~ cylinders)
GROUP = 1  # ShapeFilter group of every rig shape: no self-collision
FLEX_ANCHOR_X = 50.0  # [m] where the sagittal finger chains hang, far from the arm


@dataclass(frozen=True)
class HandPose:
    """A snapshot of the rig in the hand plane [m]; arrays are fresh copies."""

    shoulder: np.ndarray  # (2,)
    elbow: np.ndarray  # (2,)
    wrist: np.ndarray  # (2,)
    palm_angle: float  # [rad], pi/2 when the fingers point up
    palm: np.ndarray  # (P, 2) outline, the first and last points on the wrist crease
    fingers: np.ndarray  # (4, 4, 2) knuckle and three joint ends, foreshortened
    finger_flexion: np.ndarray  # (4, 3) accumulated flexion of each phalanx [rad]
    thumb: np.ndarray  # (4, 2) base, MCP, IP, tip
    joint_angles: np.ndarray  # (N_JOINTS,) [rad]
    #: +1 a right hand (the rig's own), -1 a left one (a right hand mirrored:
    #: :func:`handsim.world.mirror.mirror_pose`): which side of the palm's axis the thumb is on.
    handedness: int = 1

    def keypoints(self) -> np.ndarray:
        """(21, 2) keypoints in MediaPipe's order: wrist; thumb CMC, MCP, IP, tip; then index,
        middle, ring, little: MCP, PIP, DIP, tip."""
        return np.vstack([self.wrist[None], self.thumb, self.fingers.reshape(-1, 2)])


class Rig:
    """The pymunk space holding one arm and hand; :meth:`step` advances it by one frame."""

    def __init__(self, hand_length_m: float, shoulder: np.ndarray, wrist: np.ndarray,
                 hand_angle: float, fps: float, substeps: int = 8,
                 finger_hz: float = FINGER_HZ) -> None:
        self.length = hand_length_m
        self.finger_hz = finger_hz
        self.dt = 1.0 / (fps * substeps)
        self.substeps = substeps
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)  # the user holds the arm up; muscles are the springs
        self.shoulder = np.asarray(shoulder, dtype=float)  # the chain's pivot
        L = hand_length_m
        elbow = _elbow_ik(self.shoulder, np.asarray(wrist, float), UPPER_ARM * L, FOREARM * L)
        static = self.space.static_body
        # Body angles are continuous: the palm takes the driver's roll exactly and the arm's
        # angles follow from it by wrapped differences, so no spring starts a turn away.
        palm_end = np.asarray(wrist) + PALM_LEN * L * _unit(hand_angle)
        self.palm = _segment(self.space, wrist, palm_end, PALM_HALF_WIDTH * PALM_LEN * L,
                             hand_angle)
        fore = _direction(elbow, wrist)
        fore = hand_angle - _wrap(hand_angle - fore)
        self.forearm = _segment(self.space, elbow, wrist, FOREARM_WIDTHS[1] * L / 2, fore)
        upper = fore - _wrap(fore - _direction(self.shoulder, elbow))
        self.upper = _segment(self.space, self.shoulder, elbow, FOREARM_WIDTHS[1] * L / 2, upper)
        _pivot(self.space, static, self.upper, self.shoulder)
        _pivot(self.space, self.upper, self.forearm, elbow)
        self.space.add(pymunk.RotaryLimitJoint(self.upper, self.forearm,
                                               *np.radians(ELBOW_LIMIT_DEG)))
        _pivot(self.space, self.forearm, self.palm, wrist)
        w = math.radians(WRIST_LIMIT_DEG)
        self.space.add(pymunk.RotaryLimitJoint(self.forearm, self.palm, -w, w))

        self.driver = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.driver.position = tuple(wrist)
        self.driver.angle = hand_angle
        self.space.add(self.driver)
        m = self.palm.mass + self.forearm.mass
        k, c = _spring_constants(m, ARM_HZ, ARM_ZETA)
        self.space.add(pymunk.DampedSpring(self.driver, self.palm, (0, 0), (0, 0), 0.0, k, c))
        k, c = _spring_constants(self.palm.moment, ROLL_HZ, ARM_ZETA)
        self.space.add(pymunk.DampedRotarySpring(self.driver, self.palm, 0.0, k, c))

        self.rays: list[pymunk.Body] = []
        self.chains: list[list[pymunk.Body]] = []
        self.drives: list[pymunk.DampedRotarySpring | None] = [None] * N_JOINTS
        for f in range(4):
            self._add_finger(f)
        self.thumb = self._add_thumb()

    # -- building -------------------------------------------------------------------------
    def _palm_point(self, local: np.ndarray) -> np.ndarray:
        """Palm-local (palm lengths along, and across toward the thumb) to world."""
        P = PALM_LEN * self.length
        return np.array(self.palm.local_to_world((local[0] * P, -local[1] * P)))

    def _add_finger(self, f: int) -> None:
        L = self.length
        base = self._palm_point(KNUCKLES[f])
        tip = base + FINGER_LENS[f, 0] * L * _unit(self.palm.angle)
        ray = _segment(self.space, base, tip, FINGER_WIDTHS[f] * L / 2, self.palm.angle)
        _pivot(self.space, self.palm, ray, base)
        self.rays.append(ray)
        self._drive(self.palm, ray, joint=f, inertia=ray.moment)
        chain, prev = [], self.space.static_body
        x = np.array([FLEX_ANCHOR_X + f, 0.0])
        for p in range(3):
            nxt = x + np.array([FINGER_LENS[f, p] * L, 0.0])
            body = _segment(self.space, x, nxt, FINGER_WIDTHS[f] * L / 2 * (1 - 0.08 * p), 0.0)
            _pivot(self.space, prev, body, x)
            chain.append(body)
            prev, x = body, nxt
        for p, body in enumerate(chain):
            parent = self.space.static_body if p == 0 else chain[p - 1]
            inertia = sum(_moment_about(b, chain[p].position) for b in chain[p:])
            self._drive(parent, body, joint=4 + 3 * f + p, inertia=inertia)
        self.chains.append(chain)

    def _add_thumb(self) -> list[pymunk.Body]:
        L = self.length
        x = self._palm_point(THUMB_BASE)
        angle = self.palm.angle + math.radians(THUMB_REST_DEG)
        bodies, parent = [], self.palm
        for p in range(3):
            nxt = x + THUMB_LENS[p] * L * _unit(angle)
            body = _segment(self.space, x, nxt, THUMB_WIDTH * L / 2 * (1 - 0.08 * p), angle)
            _pivot(self.space, parent, body, x)
            bodies.append(body)
            parent, x = body, nxt
        for p, body in enumerate(bodies):
            parent = self.palm if p == 0 else bodies[p - 1]
            inertia = sum(_moment_about(b, body.position) for b in bodies[p:])
            rest = math.radians(THUMB_REST_DEG) if p == 0 else 0.0
            self._drive(parent, body, joint=16 + p, inertia=inertia, offset=rest)
        return bodies

    def _drive(self, a: pymunk.Body, b: pymunk.Body, joint: int, inertia: float,
               offset: float = 0.0) -> None:
        lo, hi = np.radians(LIMITS_DEG[joint])
        self.space.add(pymunk.RotaryLimitJoint(a, b, lo + offset, hi + offset))
        k, c = _spring_constants(inertia, self.finger_hz, FINGER_ZETA)
        # Chipmunk's rotary spring drives a.angle - b.angle to its rest angle (the limit joint
        # measures b - a), hence the minus signs here and in set_posture.
        spring = pymunk.DampedRotarySpring(a, b, -offset, k, c)
        spring.offset = offset
        self.space.add(spring)
        self.drives[joint] = spring

    # -- driving --------------------------------------------------------------------------
    def set_posture(self, targets_rad: np.ndarray) -> None:
        """Set the rest angles of the 19 joint drives (see :mod:`handsim.world.posture`)."""
        for spring, target in zip(self.drives, targets_rad, strict=True):
            spring.rest_angle = -(spring.offset + float(target))

    def set_posture_now(self, targets_rad: np.ndarray) -> None:
        """Place the joints at the targets at once (the clip's first frame), then drive them."""
        self.set_posture(targets_rad)
        for f in range(4):
            self.rays[f].angle = self.palm.angle + targets_rad[f]
            acc = 0.0
            x = np.array(self.chains[f][0].position)
            for p, body in enumerate(self.chains[f]):
                acc += targets_rad[4 + 3 * f + p]
                body.angle, body.position = acc, tuple(x)  # the angle first: it turns about the CoG
                x = x + FINGER_LENS[f, p] * self.length * _unit(acc)
        acc = self.palm.angle
        x = np.array(self.thumb[0].position)
        for p, body in enumerate(self.thumb):
            acc += targets_rad[16 + p] + (math.radians(THUMB_REST_DEG) if p == 0 else 0.0)
            body.angle, body.position = acc, tuple(x)
            x = x + THUMB_LENS[p] * self.length * _unit(acc)

    def step(self, wrist_targets: np.ndarray, angle_targets: np.ndarray) -> None:
        """Advance one frame; targets are (substeps, 2) wrist positions and (substeps,) rolls."""
        n = self.substeps
        targets = np.asarray(wrist_targets[:n], float)
        # Each sub-step's driver velocity is toward the next target; the last one holds still.
        ahead = np.vstack([targets[1:], targets[-1:]])
        velocity = ((ahead - targets) * (1.0 / self.dt)).tolist()
        position, angle = targets.tolist(), np.asarray(angle_targets[:n], float).tolist()
        for i in range(n):
            self.driver.velocity = tuple(velocity[i])
            self.driver.position = tuple(position[i])
            self.driver.angle = angle[i]
            self.space.step(self.dt)

    # -- reading --------------------------------------------------------------------------
    def joint_angles(self) -> np.ndarray:
        out = np.empty(N_JOINTS)
        for f in range(4):
            out[f] = self.rays[f].angle - self.palm.angle
            prev = 0.0
            for p, body in enumerate(self.chains[f]):
                out[4 + 3 * f + p] = body.angle - prev
                prev = body.angle
        out[16] = self.thumb[0].angle - self.palm.angle - math.radians(THUMB_REST_DEG)
        out[17] = self.thumb[1].angle - self.thumb[0].angle
        out[18] = self.thumb[2].angle - self.thumb[1].angle
        return out

    def pose(self) -> HandPose:
        L = self.length
        wrist = np.array(self.palm.position)
        angles = self.joint_angles()
        fingers = np.empty((4, 4, 2))
        flexion = np.empty((4, 3))
        for f in range(4):
            x = self._palm_point(KNUCKLES[f])
            direction = _unit(self.rays[f].angle)
            fingers[f, 0] = x
            flexion[f] = np.cumsum(angles[4 + 3 * f: 7 + 3 * f])
            for p in range(3):
                x = x + FINGER_LENS[f, p] * L * math.cos(flexion[f, p]) * direction
                fingers[f, p + 1] = x
        thumb = [np.array(b.position) for b in self.thumb]
        thumb.append(np.array(self.thumb[2].local_to_world((THUMB_LENS[2] * L, 0))))
        return HandPose(
            shoulder=self.shoulder.copy(),
            elbow=np.array(self.forearm.position),
            wrist=wrist,
            palm_angle=float(self.palm.angle),
            palm=self._palm_outline(),
            fingers=fingers,
            finger_flexion=flexion,
            thumb=np.array(thumb),
            joint_angles=angles,
        )

    def _palm_outline(self) -> np.ndarray:
        """Palm polygon (:data:`PALM_OUTLINE`) in world coordinates."""
        return np.array([self._palm_point(p) for p in PALM_OUTLINE])


def _wrap(angle: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def _unit(angle: float) -> np.ndarray:
    return np.array([math.cos(angle), math.sin(angle)])


def _direction(a: np.ndarray, b: np.ndarray) -> float:
    return math.atan2(b[1] - a[1], b[0] - a[0])


def _segment(space: pymunk.Space, a: np.ndarray, b: np.ndarray, radius: float,
             angle: float) -> pymunk.Body:
    """A dynamic body from ``a`` to ``b``: joint at the local origin, length along local +x.

    ``angle`` is the body's (continuous) angle, equal to the direction a->b modulo 2 pi.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    length = float(np.hypot(*(b - a)))
    body = pymunk.Body()
    body.position = tuple(a)
    body.angle = angle
    shape = pymunk.Segment(body, (0, 0), (length, 0), radius)
    shape.mass = SEGMENT_DENSITY * math.pi * radius**2 * length
    shape.filter = pymunk.ShapeFilter(group=GROUP)
    space.add(body, shape)
    return body


def _pivot(space: pymunk.Space, a: pymunk.Body, b: pymunk.Body, at: np.ndarray) -> None:
    space.add(pymunk.PivotJoint(a, b, tuple(map(float, at))))


def _moment_about(body: pymunk.Body, point: tuple[float, float]) -> float:
    """Moment of inertia of ``body`` about a world point (parallel-axis theorem)."""
    cog = np.array(body.local_to_world(body.center_of_gravity))
    return body.moment + body.mass * float(np.sum((cog - np.asarray(point)) ** 2))


def _spring_constants(inertia: float, hz: float, zeta: float) -> tuple[float, float]:
    """Stiffness and damping giving natural frequency ``hz`` and damping ratio ``zeta``."""
    omega = 2 * math.pi * hz
    return inertia * omega**2, 2 * zeta * inertia * omega


def _elbow_ik(shoulder: np.ndarray, wrist: np.ndarray, upper: float, fore: float) -> np.ndarray:
    """Elbow position for a two-link arm, the elbow out and below, as a seated user holds it."""
    d = wrist - shoulder
    dist = float(np.clip(np.hypot(*d), 1e-6, (upper + fore) * 0.999))
    along = (upper**2 - fore**2 + dist**2) / (2 * dist)
    across = math.sqrt(max(upper**2 - along**2, 0.0))
    u = d / np.hypot(*d)
    normal = np.array([-u[1], u[0]])  # counter-clockwise of shoulder->wrist: out and down
    return shoulder + along * u + across * normal
