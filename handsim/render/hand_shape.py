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


def tapered(a: np.ndarray, b: np.ndarray, ra: float, rb: float) -> np.ndarray:
    """(M, 2) convex polygon: the hull of circles (a, ra) and (b, rb)."""
    d = np.asarray(b, float) - np.asarray(a, float)
    length = float(np.hypot(*d))
    if length <= abs(ra - rb) + 1e-6:  # one circle holds the other: seen end-on
        centre, r = (a, ra) if ra >= rb else (b, rb)
        t = np.linspace(0, 2 * np.pi, 2 * ARC_POINTS, endpoint=False)
        return np.asarray(centre, float) + r * np.stack([np.cos(t), np.sin(t)], 1)
    theta = np.arctan2(d[1], d[0])
    phi = np.arcsin((ra - rb) / length)  # the tangents lean in toward the smaller end
    front = np.linspace(theta - np.pi / 2 - phi, theta + np.pi / 2 + phi, ARC_POINTS)
    back = np.linspace(theta + np.pi / 2 + phi, theta + 3 * np.pi / 2 - phi, ARC_POINTS)
    return np.vstack([np.asarray(b, float) + rb * np.stack([np.cos(front), np.sin(front)], 1),
                      np.asarray(a, float) + ra * np.stack([np.cos(back), np.sin(back)], 1)])


def finger_polygons(joints: np.ndarray, width: float) -> list[np.ndarray]:
    """The three phalanges of one finger: ``joints`` (4, 2) MCP, PIP, DIP, tip [px]."""
    r = FINGER_RADII * width
    return [tapered(joints[p], joints[p + 1], r[p], r[p + 1]) for p in range(3)]


def thumb_polygons(joints: np.ndarray, width: float) -> list[np.ndarray]:
    """The thumb's metacarpal and two phalanges: ``joints`` (4, 2) CMC, MCP, IP, tip [px]."""
    r = THUMB_RADII * width
    return [tapered(joints[p], joints[p + 1], r[p], r[p + 1]) for p in range(3)]


def finger_webs(fingers: np.ndarray) -> list[np.ndarray]:
    """Quads of skin between neighbouring fingers' bases: ``fingers`` (4, 4, 2) [px]."""
    up = fingers[:, 0] + WEB_REACH * (fingers[:, 1] - fingers[:, 0])
    return [np.array([fingers[f, 0], up[f], up[f + 1], fingers[f + 1, 0]]) for f in range(3)]


def thumb_web(thumb: np.ndarray, index_corner: np.ndarray) -> np.ndarray:
    """The web between the thumb and the palm's index corner: ``thumb`` (4, 2) [px]."""
    up = thumb[1] + THUMB_WEB_REACH * (thumb[2] - thumb[1])
    return np.array([thumb[0], thumb[1], up, index_corner])
