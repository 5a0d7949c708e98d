"""What a twin replays, fitted from a real clip's truth and hand landmarks: pure functions on
arrays (landmarks (N, 21, 2) [px] in MediaPipe's order, NaN where none was found).

- the wrist's path (landmark 0), :func:`wrist_path`;
- the palm's direction, wrist to middle MCP (landmark 9), :func:`palm_roll_deg`, and the
  direction that turns the simulator's hand onto the real one, :func:`hand_roll_deg`;
- five finger curls, :func:`finger_measures` inverted through the simulator's own map
  (:func:`curls`);
- the hand's length, :func:`hand_length_px`;
- the face's box over the clip, :func:`face_box`; a skin colour on the skin locus,
  :func:`onto_skin_locus`.

Image y points down; angles are counter-clockwise from +x with 90 deg up, as ``motion.roll_deg``
takes them.
"""

from __future__ import annotations

import numpy as np

from handsim.world.chromaticity import SKIN_LOCUS_G, SKIN_LOCUS_R, chromaticity, in_skin_locus
from handsim.world.plate_track import smooth_faces

WRIST, THUMB_TIP, MIDDLE_MCP = 0, 4, 9
#: The first of each digit's four keypoints (thumb CMC, then each finger's MCP).
FINGER_FIRST = (1, 5, 9, 13, 17)
#: Each finger's MCP and tip (index, middle, ring, little).
FINGER_MCP_TIP = ((5, 8), (9, 12), (13, 16), (17, 20))
INDEX_MCP, LITTLE_MCP = 5, 17
#: A face found with more than this share of its box under the hand's box is not used: the
#: hand over the face moves or mimics it.
FACE_UNDER_HAND = 0.1
#: A user's face is found in at least this share of the frames searched; a found face's centre
#: lies within this many face widths of the median face's (farther: a stray hit).
FACE_SHARE, FACE_STRAY = 0.3, 0.5
#: An angle farther than ANGLE_SPIKE_DEG from the median of the ANGLE_WINDOW frames with
#: landmarks about it is a detector's hand flipped for a frame or two (entering the picture,
#: blurred), not a turn: real hands turn at most ~20 deg a frame, so a ramp stays inside.
ANGLE_WINDOW, ANGLE_SPIKE_DEG = 5, 60.0
#: Colours are moved this far [chromaticity] inside the skin locus's edges, so that the rounded
#: integer colour stays on it.
LOCUS_MARGIN = 0.004


def fill_gaps(values: np.ndarray) -> np.ndarray:
    """(N, ...) ``values`` with the frames holding any NaN linearly interpolated from the
    nearest frames that hold none, and held at the ends; all-NaN stays all-NaN."""
    v = np.asarray(values, np.float64)
    flat = v.reshape(len(v), -1)
    known = np.isfinite(flat).all(1)
    if not known.any():
        return v.copy()
    k = np.arange(len(v))
    out = np.stack([np.interp(k, k[known], flat[known, c]) for c in range(flat.shape[1])], 1)
    return out.reshape(v.shape)


def _known(x: np.ndarray) -> np.ndarray:
    return np.isfinite(x).reshape(len(x), -1).all(1)


def wrist_path(landmarks: np.ndarray | None, centroid: np.ndarray, box: np.ndarray
               ) -> np.ndarray:
    """(N, 2) wrist [px] at every frame: landmark 0 where found; else the truth ``centroid``
    moved by the last known wrist-to-centroid offset (the first one before any is known; with
    no landmarks at all, half the truth ``box``'s height down: the wrist of a raised hand is at
    the bottom of its box); interpolated across frames with neither, held at the ends."""
    centroid = np.asarray(centroid, np.float64)
    n = len(centroid)
    wrist = np.full((n, 2), np.nan) if landmarks is None else np.array(landmarks[:, WRIST])
    have = _known(wrist)
    offsets = wrist - centroid
    with_offset = have & _known(centroid)
    if with_offset.any():
        k = np.arange(n)
        last = np.maximum.accumulate(np.where(with_offset, k, -1))
        first = int(np.flatnonzero(with_offset)[0])
        offset = offsets[np.where(last >= 0, last, first)]
    else:
        offset = np.stack([np.zeros(n), np.asarray(box, np.float64)[:, 3] / 2], 1)
    fill = ~have & _known(centroid)
    wrist[fill] = centroid[fill] + offset[fill]
    return fill_gaps(wrist)


def palm_roll_deg(landmarks: np.ndarray) -> np.ndarray | None:
    """(N,) palm direction, wrist to middle MCP [deg, counter-clockwise from +x, 90 up], the
    gaps interpolated on the unwrapped angle and held at the ends; None where no frame has
    landmarks."""
    d = landmarks[:, MIDDLE_MCP] - landmarks[:, WRIST]
    return _unwrapped_deg(np.arctan2(-d[:, 1], d[:, 0]))


def despiked(values: np.ndarray, width: int, limit: float) -> np.ndarray:
    """(N,) ``values`` with each one farther than ``limit`` from the median of the ``width``
    values about it (the window kept whole at the ends, shifted inward) replaced by that
    median: a spike of a frame or two goes, a ramp stays."""
    n = len(values)
    start = np.clip(np.arange(n) - width // 2, 0, max(n - width, 0))
    med = np.array([np.median(values[s:s + width]) for s in start])
    return np.where(np.abs(values - med) > limit, med, values)


def _unwrapped_deg(angle: np.ndarray) -> np.ndarray | None:
    """(N,) angles [rad, NaN where unknown] unwrapped over the known frames, a detector's
    flips of a frame or two removed (:func:`despiked` over ANGLE_WINDOW known frames, by
    ANGLE_SPIKE), the gaps interpolated and held at the ends, in degrees with the first in
    (-180, 180]; None if none is known."""
    known = np.isfinite(angle)
    if not known.any():
        return None
    out = np.full(len(angle), np.nan)
    out[known] = despiked(np.unwrap(angle[known]), ANGLE_WINDOW, np.radians(ANGLE_SPIKE_DEG))
    deg = np.degrees(fill_gaps(out))
    return deg - 360.0 * np.round((deg[0] - 1e-9) / 360.0)


def hand_template(shapes: np.ndarray, levels: np.ndarray, curl: np.ndarray) -> np.ndarray:
    """(21, 2) the simulator's hand at five ``curl``s: each finger's keypoints (the thumb's
    four, each finger's MCP to tip) interpolated between ``shapes`` (L, 21, 2), its keypoints
    posed at every curl of ``levels`` (L,); wrist and palm as posed."""
    out = shapes[0].copy()
    for f, first in enumerate(FINGER_FIRST):
        for j in range(first, first + 4):
            out[j] = [np.interp(curl[f], levels, shapes[:, j, c]) for c in (0, 1)]
    return out


def hand_roll_deg(landmarks: np.ndarray, curl: np.ndarray, shapes: np.ndarray,
                  levels: np.ndarray) -> np.ndarray | None:
    """(N,) the direction [deg, as :func:`palm_roll_deg`] to turn the simulator's hand to so
    that it best covers the real one: per frame, the rotation about the wrist that brings the
    simulator's keypoints (:func:`hand_template` at that frame's ``curl``; ``shapes`` with the
    wrist at 0 and the palm along +x, y up) nearest the landmarks in least squares (2-D
    Procrustes). A hand seen palm-on gets its palm direction; one seen edge-on, its fingers
    hanging across the palm's axis in the picture, gets the direction its whole hand points
    (the simulator's fingers curl toward the camera only). Gaps as :func:`palm_roll_deg`."""
    rel = (landmarks - landmarks[:, WRIST:WRIST + 1]) * (1.0, -1.0)  # y up
    angle = np.full(len(landmarks), np.nan)
    for k in np.flatnonzero(_known(landmarks) & _known(curl)):
        a, b = hand_template(shapes, levels, curl[k]), rel[k]
        cross = np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
        angle[k] = np.arctan2(cross, np.sum(a * b))
    return _unwrapped_deg(angle)


def palm_axes(landmarks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(along (N, 2), across (N, 2), palm length (N,)): the unit palm axis wrist -> middle
    MCP, the unit axis across it toward the index side (little MCP -> index MCP, made
    perpendicular), and the wrist -> middle MCP distance [px]."""
    along = landmarks[:, MIDDLE_MCP] - landmarks[:, WRIST]
    length = np.hypot(along[:, 0], along[:, 1])
    along = along / np.where(length > 0, length, np.nan)[:, None]
    across = landmarks[:, INDEX_MCP] - landmarks[:, LITTLE_MCP]
    across = across - np.sum(across * along, 1)[:, None] * along
    across = across / np.hypot(across[:, 0], across[:, 1])[:, None]
    return along, across, length


def finger_measures(landmarks: np.ndarray) -> np.ndarray:
    """(N, 5) how far each finger reaches, in palm lengths, the same for a left or right hand,
    palm or back on: the thumb tip's offset from the wrist across the palm toward the index
    side (large: out; small or negative: tucked across the palm), and each finger's tip beyond
    its MCP along the palm axis (about 0.9 straight; 0 or below: curled into a fist)."""
    along, across, length = palm_axes(landmarks)
    out = [np.sum((landmarks[:, THUMB_TIP] - landmarks[:, WRIST]) * across, 1) / length]
    for mcp, tip in FINGER_MCP_TIP:
        out.append(np.sum((landmarks[:, tip] - landmarks[:, mcp]) * along, 1) / length)
    return np.stack(out, 1)


def curls(measures: np.ndarray, levels: np.ndarray, table: np.ndarray) -> np.ndarray:
    """(N, 5) curls in [0, 1] that give ``measures`` (:func:`finger_measures`) on the
    simulator's hand, whose measures at curl ``levels`` (L,) are ``table`` (L, 5), falling as
    the curl grows: each finger's measure inverted through that map (made monotone), held at
    0 and 1 beyond its ends; gaps interpolated, held at the ends."""
    out = np.empty(measures.shape)
    for f in range(measures.shape[1]):
        falling = np.minimum.accumulate(table[:, f])
        out[:, f] = np.interp(measures[:, f], falling[::-1], levels[::-1])
    out[~_known(measures)] = np.nan
    return np.clip(fill_gaps(out), 0.0, 1.0)


def palm_span(landmarks: np.ndarray) -> np.ndarray:
    """(N,) the knuckles' span [px]: index MCP to little MCP across the palm's axis (a palm
    tilted away, shortened along its axis, keeps it)."""
    along, _, _ = palm_axes(landmarks)
    d = landmarks[:, INDEX_MCP] - landmarks[:, LITTLE_MCP]
    return np.abs(d[:, 0] * along[:, 1] - d[:, 1] * along[:, 0])


def hand_length_px(landmarks: np.ndarray, hand_per_palm: float, span_per_palm: float
                   ) -> float | None:
    """The hand's length [px, wrist crease to middle fingertip, open]: the median over frames of
    the palm's length in the picture, times the simulator's hand length per palm length. A palm
    tilted away is shorter in the picture, and one turned edge-on narrower, so each frame takes
    the larger of its length and its knuckles' span (:func:`palm_span`) over the simulator's
    span per palm length. None where no frame has landmarks."""
    _, _, length = palm_axes(landmarks)
    palm = np.fmax(length, palm_span(landmarks) / span_per_palm)
    palm = palm[np.isfinite(palm)]
    return float(np.median(palm) * hand_per_palm) if len(palm) else None


def overlap_share(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(N,) share of each box ``a`` (N, 4) x, y, w, h covered by box ``b`` (N, 4); 0 where
    either is NaN."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    w = np.minimum(a[:, 0] + a[:, 2], b[:, 0] + b[:, 2]) - np.maximum(a[:, 0], b[:, 0])
    h = np.minimum(a[:, 1] + a[:, 3], b[:, 1] + b[:, 3]) - np.maximum(a[:, 1], b[:, 1])
    share = np.clip(w, 0, None) * np.clip(h, 0, None) / (a[:, 2] * a[:, 3])
    return np.nan_to_num(share, nan=0.0)


def face_box(found: np.ndarray, hand_box: np.ndarray, rate: float) -> np.ndarray | None:
    """The face's box (x, y, w, h) [px] over a clip from the faces ``found`` (K, 4) in K frames
    searched ``rate`` times a second (NaN where none was found), ``hand_box`` (K, 4) the
    truth's there: faces the hand covers by more than FACE_UNDER_HAND are left out, and faces
    whose centre lies more than FACE_STRAY of the median face's width from the median centre
    (a cascade's stray hits on clutter); found in fewer than FACE_SHARE of the searches, there
    is no face (a stray hit is not a user); else the median of the rest, smoothed as a
    plate's are (:func:`~handsim.world.plate_track.smooth_faces`)."""
    found = np.array(found, np.float64)
    found[overlap_share(found, hand_box) > FACE_UNDER_HAND] = np.nan
    seen = _known(found)
    if seen.sum() < FACE_SHARE * len(found) or not seen.any():
        return None
    centre = found[:, :2] + found[:, 2:] / 2
    middle, width = np.median(centre[seen], axis=0), np.median(found[seen, 2])
    found[np.hypot(*(centre - middle).T) > FACE_STRAY * width] = np.nan
    if _known(found).sum() < FACE_SHARE * len(found):
        return None
    return np.median(smooth_faces(found, rate), axis=0)


def onto_skin_locus(rgb: np.ndarray) -> tuple[int, int, int]:
    """``rgb`` moved onto the skin locus: its chromaticity clamped into the locus (LOCUS_MARGIN
    inside its edges), its sum kept (lowered only to keep every channel <= 255), rounded."""
    rgb = np.asarray(rgb, np.float64)
    total = max(float(rgb.sum()), 3.0)
    r, g = chromaticity(rgb)
    r = float(np.clip(r, SKIN_LOCUS_R[0] + LOCUS_MARGIN, SKIN_LOCUS_R[1] - LOCUS_MARGIN))
    g = float(np.clip(g, SKIN_LOCUS_G[0] + LOCUS_MARGIN, SKIN_LOCUS_G[1] - LOCUS_MARGIN))
    out = np.array([r, g, 1.0 - r - g]) * total
    out = np.round(out * min(1.0, 255.0 / out.max()))
    if not in_skin_locus(out):  # a very dark colour rounds off the locus: take a lighter one
        return onto_skin_locus(out * 2.0)
    return int(out[0]), int(out[1]), int(out[2])
