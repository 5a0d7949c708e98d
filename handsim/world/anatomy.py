"""Hand proportions as ratios of 21 keypoints, the measure the rig is built to.

The same functions measure real hands (landmarks from an outside detector,
:mod:`handsim.eval.fidelity.proportions`) and the rig (its keypoints in the open posture), so the
two are compared on one scale. Lengths are divided by the palm length (wrist to middle-finger MCP,
keypoints 0 and 9) and positions are given in the palm's frame: ``along`` the wrist->middle-MCP
axis and ``across`` it toward the thumb, both in palm lengths. Angles are in degrees, positive
toward the thumb. The measured values ship in ``anatomy.toml`` beside this module.
"""

from __future__ import annotations

import tomllib
from importlib import resources

import numpy as np

FINGERS = ("index", "middle", "ring", "little")
#: Keypoint indices of each finger's MCP, PIP, DIP and tip (MediaPipe's order).
CHAINS = np.array([[5, 6, 7, 8], [9, 10, 11, 12], [13, 14, 15, 16], [17, 18, 19, 20]])
THUMB = np.array([1, 2, 3, 4])  # CMC, MCP, IP, tip
#: A finger counts as straight when its tip is this share of its path length from its MCP.
STRAIGHT_SHARE = 0.95


def palm_frame(kp: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Unit axis wrist->middle MCP, unit normal toward the thumb, and the palm length [px]."""
    d = kp[9] - kp[0]
    length = float(np.hypot(*d))
    u = d / length
    n = np.array([-u[1], u[0]])
    if np.dot(kp[5] - kp[17], n) < 0:  # the index MCP lies on the thumb side
        n = -n
    return u, n, length


def straight(kp: np.ndarray) -> bool:
    """True when all four fingers are straight (the open posture, whatever their spread)."""
    path = np.linalg.norm(np.diff(kp[CHAINS], axis=1), axis=2).sum(axis=1)
    reach = np.linalg.norm(kp[CHAINS[:, 3]] - kp[CHAINS[:, 0]], axis=1)
    return bool(np.all(reach >= STRAIGHT_SHARE * path))


def ratios(kp: np.ndarray) -> dict[str, float]:
    """Palm-relative proportions of one hand from its (21, 2) keypoints."""
    kp = np.asarray(kp, dtype=np.float64)
    u, n, palm = palm_frame(kp)

    def local(p: np.ndarray) -> tuple[float, float]:
        return float(np.dot(p - kp[0], u) / palm), float(np.dot(p - kp[0], n) / palm)

    def angle(v: np.ndarray) -> float:
        return float(np.degrees(np.arctan2(np.dot(v, n), np.dot(v, u))))

    out: dict[str, float] = {}
    segments = np.linalg.norm(np.diff(kp[CHAINS], axis=1), axis=2) / palm  # (4, 3)
    for name, seg in zip(FINGERS, segments, strict=True):
        out[f"{name}_length"] = float(seg.sum())
    for p, frac in enumerate(segments[1] / segments[1].sum(), start=1):
        out[f"middle_p{p}_share"] = float(frac)
    for name, mcp in zip(FINGERS, CHAINS[:, 0], strict=True):
        if name != "middle":  # the middle MCP is (1, 0) by definition
            out[f"{name}_mcp_along"], out[f"{name}_mcp_across"] = local(kp[mcp])
    out["palm_width"] = float(np.hypot(*(kp[5] - kp[17])) / palm)
    out["thumb_cmc_along"], out["thumb_cmc_across"] = local(kp[1])
    thumb = np.linalg.norm(np.diff(kp[THUMB], axis=0), axis=1) / palm
    for p, length in enumerate(thumb, start=1):
        out[f"thumb_seg{p}_length"] = float(length)
    out["thumb_angle_deg"] = angle(kp[2] - kp[1])
    dirs = [angle(kp[c[3]] - kp[c[0]]) for c in CHAINS]
    for a, b, d0, d1 in zip(FINGERS, FINGERS[1:], dirs, dirs[1:], strict=False):
        out[f"spread_{a}_{b}_deg"] = d0 - d1
    return out


def measured() -> dict[str, dict[str, float]]:
    """The real hands' proportions shipped with the package: per ratio ``median``, ``q25``,
    ``q75`` and ``n`` (frames), measured from open hands by
    :mod:`handsim.eval.fidelity.proportions`."""
    text = resources.files("handsim.world").joinpath("anatomy.toml").read_text()
    return tomllib.loads(text)["ratios"]


def rig_keypoints(posture: str = "open") -> np.ndarray:
    """(21, 2) keypoints [hand lengths] of a rig placed in ``posture``, fingers up."""
    from handsim.world.posture import POSTURES
    from handsim.world.rig import Rig

    rig = Rig(1.0, np.array([0.0, -1.5]), np.array([0.0, 0.0]), np.pi / 2, fps=30.0)
    rig.set_posture_now(POSTURES[posture].vector())
    return rig.pose().keypoints()


def rig_ratios(posture: str = "open") -> dict[str, float]:
    """The rig's proportions in ``posture`` (held still), on the same scale as :func:`ratios`,
    with its proximal phalanges' widths."""
    from handsim.world.hand_dimensions import FINGER_WIDTHS

    kp = rig_keypoints(posture)
    out = ratios(kp)
    palm = palm_frame(kp)[2]
    for name, width in zip(FINGERS, FINGER_WIDTHS, strict=True):
        out[f"{name}_width"] = float(width / palm)
    return out
