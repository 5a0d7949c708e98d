"""The hand's drawn outline: tapered phalanges with rounded pads, finger webs, the thumb's web.

Pure functions on (N, 2) float pixel arrays returning convex polygons, so one fill draws each
part on the colour, alpha, label and part canvases alike. A finger narrows from its knuckle to
its tip (radii as shares of its proximal phalanx's measured width), each phalanx being the
convex hull of its two joint circles, so a fingertip ends in a round pad and a phalanx seen
end-on (flexed toward the camera) is a round knuckle, not a stub.
"""

from __future__ import annotations

import numpy as np

#: Half-widths at the MCP, PIP, DIP and tip, as shares of the proximal phalanx's width: real
#: fingers narrow about a fifth from knuckle to pad (anthropometric breadths at the joints).
FINGER_RADII = np.array([0.53, 0.47, 0.43, 0.39])
#: The thumb's half-widths at the CMC (inside the thenar bulge), MCP, IP and tip, as shares
#: of the thumb's width.
THUMB_RADII = np.array([0.85, 0.52, 0.48, 0.42])
#: Webs join neighbouring fingers this share of the way up their proximal phalanges.
WEB_REACH = 0.3
#: The thumb's web reaches this share of the way up the thumb's proximal phalanx.
THUMB_WEB_REACH = 0.25
ARC_POINTS = 9  # points on each rounded end


_ARC = np.linspace(0.0, 1.0, ARC_POINTS)  # where each rounded end's points lie on its arc


def chains(joints: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """The segments of C chains of K + 1 ``joints`` (C, K + 1, 2) [px] with ``radii``
    (C, K + 1) at them, as (C, K, 2 * ARC_POINTS, 2) polygons: each the hull of its two joint
    circles; a segment seen end-on (shorter than its radii differ) is the larger circle."""
    a, b = joints[:, :-1], joints[:, 1:]
    ra, rb = radii[:, :-1, None], radii[:, 1:, None]
    d = b - a
    length = np.hypot(d[..., 0], d[..., 1])[..., None]
    end_on = length[..., 0] <= np.abs(ra - rb)[..., 0] + 1e-6
    theta = np.arctan2(d[..., 1], d[..., 0])[..., None]
    phi = np.arcsin(np.clip((ra - rb) / np.maximum(length, 1e-9), -1.0, 1.0))
    # Tangents lean in toward the smaller end: the front arc on b, the back arc on a.
    lo = theta - np.pi / 2 - phi
    front = lo + _ARC * (np.pi + 2 * phi)
    back = theta + np.pi / 2 + phi + _ARC * (np.pi - 2 * phi)
    pts = np.concatenate([b[..., None, :] + rb[..., None] * _unit(front),
                          a[..., None, :] + ra[..., None] * _unit(back)], axis=-2)
    if end_on.any():
        big = np.where(ra >= rb, ra, rb)[..., 0]
        centre = np.where(ra >= rb, a, b)
        circles = centre[..., None, :] + big[..., None, None] * _AROUND
        pts[end_on] = circles[end_on]
    return pts


def _unit(angles: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(angles), np.sin(angles)], axis=-1)


_AROUND = _unit(np.linspace(0.0, 2 * np.pi, 2 * ARC_POINTS, endpoint=False))


def hand_polygons(fingers: np.ndarray, thumb: np.ndarray, finger_widths, thumb_width: float
                  ) -> np.ndarray:
    """Every phalanx of the hand in one array (5, 3, 2 * ARC_POINTS, 2) [px]: the four
    fingers' (``fingers`` (4, 4, 2) MCP, PIP, DIP, tip) then the thumb's metacarpal and two
    phalanges (``thumb`` (4, 2) CMC, MCP, IP, tip); widths [px] as the hand's."""
    joints = np.concatenate([np.asarray(fingers, float), np.asarray(thumb, float)[None]])
    radii = np.vstack([FINGER_RADII * np.asarray(finger_widths, float)[:, None],
                       THUMB_RADII * thumb_width])
    return chains(joints, radii)


def finger_webs(fingers: np.ndarray) -> np.ndarray:
    """Quads of skin between neighbouring fingers' bases, (3, 4, 2): ``fingers`` (4, 4, 2)
    [px]."""
    up = fingers[:, 0] + WEB_REACH * (fingers[:, 1] - fingers[:, 0])
    return np.stack([fingers[:-1, 0], up[:-1], up[1:], fingers[1:, 0]], axis=1)


def thumb_web(thumb: np.ndarray, index_corner: np.ndarray) -> np.ndarray:
    """The web between the thumb and the palm's index corner: ``thumb`` (4, 2) [px]."""
    up = thumb[1] + THUMB_WEB_REACH * (thumb[2] - thumb[1])
    return np.array([thumb[0], thumb[1], up, index_corner])
