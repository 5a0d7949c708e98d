"""Hand postures as joint-angle targets for the rig's damped rotary springs.

Angles in degrees. Fingers (index, middle, ring, little) have an in-plane abduction (+ toward the
little-finger side) and three flexions (MCP, PIP, DIP; + curls the finger toward the camera,
i.e. toward the palm, which faces the camera). The thumb moves in the image plane: CMC, MCP and
IP angles, + across the palm. Values follow the usual ranges of motion (MCP 0-90, PIP 0-110,
DIP 0-80 deg) and photographs of each posture seen palm-on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Posture:
    """Joint targets [deg] for one posture."""

    abduction: tuple[float, float, float, float]
    flexion: tuple[tuple[float, float, float], ...]  # 4 fingers x (MCP, PIP, DIP)
    thumb: tuple[float, float, float]  # CMC, MCP, IP

    def vector(self) -> np.ndarray:
        """All targets as one (19,) array in radians, in the rig's joint order."""
        flat = [*self.abduction, *np.ravel(self.flexion), *self.thumb]
        return np.radians(np.asarray(flat, dtype=np.float64))


_CURLED = (85.0, 100.0, 65.0)
_STRAIGHT = (4.0, 6.0, 4.0)
#: A fist as real ones are shown to a camera: in the 21 landmarks of the shared clips' and
#: photos' fists (every finger's tip nearer the wrist than its PIP; 262 frames from 3 sources),
#: in the palm's frame (wrist at 0, the middle MCP at (1, 0), the index side +y), the median
#: of the 3 sources' medians puts the index and middle PIP knuckles 1.31 and 1.29 palm lengths
#: out (the MCPs flex about 50 deg, not 85), the middle fingertip at 0.74 and the thumb's tip
#: out beside the index at (1.01, 0.95), not across the fingers.
FIST_LAYOUT = {"middle_pip": (1.29, 0.07), "middle_tip": (0.74, 0.13), "thumb_tip": (1.01, 0.95)}
_FIST = (50.0, 100.0, 65.0)

POSTURES: dict[str, Posture] = {
    # Open: the spread measured between straight fingers (``handtrack anatomy``: index-middle
    # 16.5, middle-ring 7.2, ring-little 17.2 deg); spread: wider, to the abduction limits.
    "open": Posture((-16, 0, 7, 24), (_STRAIGHT,) * 4, (8, 4, 4)),
    "spread": Posture((-24, -3, 12, 25), ((0, 2, 2),) * 4, (-12, 0, 0)),
    "relaxed": Posture((-3, 0, 3, 7), ((18, 32, 18), (20, 35, 20), (24, 38, 22), (28, 42, 25)),
                       (14, 12, 10)),
    "fist": Posture((0, 0, 1, 3), (_FIST,) * 4, (-2, 5, 5)),  # see FIST_LAYOUT
    "point": Posture((-2, 0, 1, 3), (_STRAIGHT, _CURLED, _CURLED, _CURLED), (42, 30, 25)),
    "pinch": Posture((-2, 0, 4, 9), ((40, 55, 35), (12, 15, 8), (10, 12, 6), (10, 12, 6)),
                     (38, 22, 15)),
    "thumb_up": Posture((0, 0, 1, 3), (_CURLED,) * 4, (28, -5, -8)),
}


#: A curl mixes these postures' joints: open (0) to fist (1) for the fingers, open to the
#: point's thumb, tucked across the palm, for the thumb (:func:`curl_vector`).
CURL_ENDS = ("open", "fist", "point")


def curl_vector(curl) -> np.ndarray:
    """Joint targets (19,) [rad] for five curls (thumb, index, middle, ring, little; 0 as the
    open hand, 1 curled): each finger's joints and abduction mixed between the open hand and the
    fist, the thumb's between the open hand and tucked across the palm (how a replay's fitted
    curls drive the rig)."""
    c = np.clip(np.asarray(curl, np.float64), 0.0, 1.0)
    op, fi, tucked = (POSTURES[name] for name in CURL_ENDS)
    abduction = np.add(op.abduction, c[1:] * np.subtract(fi.abduction, op.abduction))
    flexion = np.add(op.flexion, c[1:, None] * np.subtract(fi.flexion, op.flexion))
    thumb = np.add(op.thumb, c[0] * np.subtract(tucked.thumb, op.thumb))
    return np.radians(np.concatenate([abduction, flexion.ravel(), thumb]))
