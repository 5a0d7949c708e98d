"""A left hand as a right one seen in a mirror.

The rig (:class:`~handsim.world.rig.Rig`) is a right arm. A left arm is the same arm reflected
about a vertical line (x = ``axis`` in the hand plane, through the face): its rig runs on
reflected targets and its pose is reflected back, which keeps the keypoints' meaning and puts the
thumb on the correct side (a reflection turns a right hand into a left one).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from handsim.world.rig import HandPose


def mirror_points(points: np.ndarray, axis: float) -> np.ndarray:
    """(..., 2) points [m] reflected about the vertical line x = ``axis``; a fresh array."""
    out = np.array(points, dtype=np.float64)
    out[..., 0] = 2.0 * axis - out[..., 0]
    return out


def mirror_angles(angles: np.ndarray) -> np.ndarray:
    """Directions [rad, counter-clockwise from +x] reflected about a vertical line."""
    return math.pi - np.asarray(angles, dtype=np.float64)


def mirror_pose(pose: HandPose, axis: float) -> HandPose:
    """``pose`` reflected about x = ``axis``: a right hand's pose as the left hand's, and back.

    Joint angles and flexions are the same (the fingers bend alike); positions reflect, the
    palm's direction reflects and the handedness flips.
    """
    return dataclasses.replace(
        pose,
        shoulder=mirror_points(pose.shoulder, axis), elbow=mirror_points(pose.elbow, axis),
        wrist=mirror_points(pose.wrist, axis), palm_angle=float(mirror_angles(pose.palm_angle)),
        palm=mirror_points(pose.palm, axis), fingers=mirror_points(pose.fingers, axis),
        finger_flexion=pose.finger_flexion.copy(), thumb=mirror_points(pose.thumb, axis),
        joint_angles=pose.joint_angles.copy(), handedness=-pose.handedness)


def mirrored_layout(layout, axis: float):
    """A :class:`~handsim.world.scene.Layout` with the arm on the body's other side: its
    shoulder and pivot reflected about x = ``axis``."""
    return dataclasses.replace(layout, shoulder_hand_m=mirror_points(layout.shoulder_hand_m, axis),
                               pivot_hand_m=mirror_points(layout.pivot_hand_m, axis))
