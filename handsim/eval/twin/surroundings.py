"""What surrounds a real clip's hand, measured for its twin: bare forearms or sleeves, and a plain
wall or a furnished room behind the user.

- Sleeves: the share of skin along the forearm, sampled beyond the wrist on the line from the
  middle knuckle through the wrist (the forearm's direction seen palm-on), in every frame with
  landmarks: skin there most of the time is a bare forearm (``sleeve_length`` short).
- Backdrop: the top corners and the sides of the frame, away from the face and hand, are the
  room around the user: with fewer edges than PLAIN_EDGES it is a plain wall or backdrop
  (``scene.background = "plain"``) of the colour seen there, taken back to neutral light by the
  ratio of the skin's neutral colour to the skin as the clip shows it.
"""

from __future__ import annotations

import cv2
import numpy as np

#: Forearm samples: from this many to this many palm lengths (wrist to middle knuckle) beyond
#: the wrist, and this far to either side of the line [palm lengths].
FOREARM_SPAN, FOREARM_HALF_WIDTH = (0.25, 1.25), 0.25
#: Samples along and across the forearm.
ALONG, ACROSS = 8, 5
#: The forearm is looked for along the palm's line and turned this far about the wrist [deg]:
#: a wrist bends up to about 80 deg (signers' hands hang 70-90 deg off their forearms).
WRIST_TURNS_DEG = (-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0)
#: Skin like the palm's: chromaticity (r, g) within SKIN_RG, brightness within a factor
#: SKIN_LEVEL; PALM_SAMPLES points sample the palm.
SKIN_RG, SKIN_LEVEL, PALM_SAMPLES = 0.03, 1.8, 7
#: A forearm is bare where at least BARE_SHARE of it is skin in the median frame (a sleeve
#: shows none; blur, shadow and a dim light hide part of a bare one: the shared clips' bare
#: forearms read 0.45-0.65); its sleeve then ends at SLEEVE_BARE (a T-shirt's, above the
#: elbow), else at the wrist.
BARE_SHARE, SLEEVE_BARE = 0.3, 0.1
#: The wall: the frame's top corners and sides, this share of its width and height.
CORNER_W, CORNER_H = 0.2, 0.3
#: A wall is plain where under PLAIN_EDGES of its pixels are edges: a gradient over EDGE_DN
#: per pixel (Sobel) after a blur of EDGE_SIGMA px (noise and compression are not edges).
#: The drawn office's top corners hold 0.05-0.31 (its door, shelves, notices; 12 episodes of
#: quick/001, quick/010, table1/000-2, extra/second_person), the shared real clips' 0-0.03.
PLAIN_EDGES, EDGE_DN, EDGE_SIGMA = 0.035, 40.0, 1.5
#: The wall is plain where this percentile of its samples (regions x frames) is: most of the
#: room around the user, not just a corner of it.
PLAIN_PERCENTILE = 75
#: Frames sampled for the wall.
WALL_FRAMES = 12


def forearm_points(landmarks: np.ndarray, turn_deg: float = 0.0) -> np.ndarray:
    """(ALONG * ACROSS, 2) sample points [px] over where the forearm would lie beyond the wrist
    of one frame's (21, 2) landmarks: on the line from the middle knuckle through the wrist,
    turned by ``turn_deg`` about the wrist (a bent wrist)."""
    wrist, knuckle = landmarks[0], landmarks[9]
    palm = wrist - knuckle
    length = float(np.hypot(*palm))
    a = np.arctan2(palm[1], palm[0]) + np.radians(turn_deg)
    u = np.array([np.cos(a), np.sin(a)])
    n = np.array([-u[1], u[0]])
    t = np.linspace(*FOREARM_SPAN, ALONG) * length
    s = np.linspace(-FOREARM_HALF_WIDTH, FOREARM_HALF_WIDTH, ACROSS) * length
    return (wrist + t[:, None, None] * u + s[None, :, None] * n).reshape(-1, 2)


def forearm_share(frame: np.ndarray, landmarks: np.ndarray) -> float | None:
    """The most skin like the palm's along any of the directions the forearm may leave the
    wrist in (WRIST_TURNS_DEG about the palm's line), None where none is in view."""
    palm = palm_points(landmarks)
    shares = [skin_share(frame, forearm_points(landmarks, turn), palm)
              for turn in WRIST_TURNS_DEG]
    seen = [v for v in shares if v is not None]
    # Most directions out of view: the forearm leaves the frame, unseen (not a sleeve).
    return max(seen) if len(seen) > len(shares) // 2 else None


def palm_points(landmarks: np.ndarray) -> np.ndarray:
    """(PALM_SAMPLES, 2) points [px] inside the palm: between the wrist and the knuckles."""
    corners = landmarks[[0, 5, 9, 13, 17]]
    w = np.linspace(0.2, 0.8, PALM_SAMPLES)
    centre = corners[1:].mean(0)
    return landmarks[0] + w[:, None] * (centre - landmarks[0])


def _pixels(frame: np.ndarray, points: np.ndarray) -> np.ndarray | None:
    h, w = frame.shape[:2]
    p = np.floor(points).astype(int)
    inside = (p[:, 0] >= 0) & (p[:, 0] < w) & (p[:, 1] >= 0) & (p[:, 1] < h)
    if inside.sum() < len(points) / 2:
        return None
    return frame[p[inside, 1], p[inside, 0]].astype(np.float64)


def skin_share(frame: np.ndarray, points: np.ndarray, palm: np.ndarray) -> float | None:
    """The share of ``points`` whose pixels look like the ``palm`` points' skin in this frame:
    chromaticity within SKIN_RG of the palm's median, brightness within SKIN_LEVEL of it (None:
    fewer than half of either in view). The palm, not a fixed skin locus: under a coloured
    light real skin leaves the locus, and stays like itself."""
    px, ref = _pixels(frame, points), _pixels(frame, palm)
    if px is None or ref is None:
        return None
    rg = lambda a: a[:, :2] / np.maximum(a.sum(1, keepdims=True), 1.0)  # noqa: E731
    ref_rg, ref_level = np.median(rg(ref), 0), max(float(np.median(ref.mean(1))), 1.0)
    level = px.mean(1) / ref_level
    like = (np.hypot(*(rg(px) - ref_rg).T) < SKIN_RG) & (level > 1 / SKIN_LEVEL) & (
        level < SKIN_LEVEL)
    return float(like.mean())


def sleeve_length(frames, landmarks: np.ndarray | None) -> float | None:
    """``sleeve_length`` (0 short .. 1 to the wrist) from the median skin share along the
    forearm over the frames with landmarks; None without landmarks or a forearm in view."""
    if landmarks is None:
        return None
    shares = []
    for frame, lm in zip(frames, landmarks, strict=True):
        if np.isfinite(lm).all():
            share = forearm_share(frame, lm)
            if share is not None:
                shares.append(share)
    if not shares:
        return None
    return SLEEVE_BARE if float(np.median(shares)) >= BARE_SHARE else 1.0


def edge_share(rgb: np.ndarray) -> float:
    """The share of ``rgb``'s pixels on an edge (module docstring: PLAIN_EDGES)."""
    g = cv2.GaussianBlur(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY).astype(np.float32), (0, 0),
                         EDGE_SIGMA)
    m = np.hypot(cv2.Sobel(g, cv2.CV_32F, 1, 0), cv2.Sobel(g, cv2.CV_32F, 0, 1))
    return float((m > EDGE_DN).mean())


def wall_regions(shape: tuple[int, ...]) -> list[tuple[slice, slice]]:
    """The frame's two top corners (CORNER_W x CORNER_H of it) and, below them, its two
    sides down to the bottom (CORNER_W wide): what lies around a seated user."""
    h, w = shape[:2]
    cw, ch = int(w * CORNER_W), int(h * CORNER_H)
    return [(slice(0, ch), slice(0, cw)), (slice(0, ch), slice(w - cw, w)),
            (slice(ch, h), slice(0, cw)), (slice(ch, h), slice(w - cw, w))]


def backdrop(frames, hand_boxes: np.ndarray, face: np.ndarray | None,
             neutral_over_seen: np.ndarray | None) -> dict:
    """``scene`` keys for the room: ``background = "plain"`` with ``wall_rgb`` when the top
    corners (where clear of the ``face`` and that frame's hand box) are plain, else nothing
    (the drawn office). ``neutral_over_seen`` (3,) takes the colour seen back to neutral light."""
    idx = np.unique(np.linspace(0, len(frames) - 1, min(WALL_FRAMES, len(frames))).astype(int))
    densities, colours = [], []
    for sl in wall_regions(frames[0].shape):
        if _overlaps(sl, face):
            continue
        for k in idx:
            if _overlaps(sl, hand_boxes[k]):
                continue
            patch = frames[k][sl]
            densities.append(edge_share(patch))
            colours.append(np.median(patch.reshape(-1, 3), 0))
    if not densities or np.percentile(densities, PLAIN_PERCENTILE) >= PLAIN_EDGES:
        return {}
    wall = np.median(colours, 0) * (1.0 if neutral_over_seen is None else neutral_over_seen)
    return {"background": "plain", "wall_rgb": [int(v) for v in np.clip(np.round(wall), 0, 255)]}


def _overlaps(sl: tuple[slice, slice], box: np.ndarray) -> bool:
    """Whether box (x, y, w, h) overlaps the region ``sl`` (rows, columns)."""
    if box is None or not np.all(np.isfinite(box)):
        return False
    x, y, w, h = box
    return x < sl[1].stop and x + w > sl[1].start and y < sl[0].stop and y + h > sl[0].start
