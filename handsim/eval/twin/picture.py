"""Measures of a real clip's picture for its twin (:mod:`~handsim.eval.twin.photometry` inverts
them through the simulator's response): the scene's brightness and colour away from the hand,
its change over the clip, a region's colour, temporal noise, JPEG's block grid, the smear of a
moving hand and the room's corners, each the same on a real frame and a simulated one, each as
``handtrack fidelity`` reads it where it reads one (:mod:`handsim.eval.fidelity.meter`).
"""

from __future__ import annotations

import cv2
import numpy as np

from handsim.eval.fidelity.colour_overlap import inner_half
from handsim.io.frame_stats import temporal_noise
from handsim.world.chromaticity import skin_locus_mask
from handsim.world.lighting import smoothstep

#: A frame darker than this mean grey [DN] is blank (a black last frame), not the room.
BLANK_DN = 8.0
#: The scene: pixels outside the hand's box grown by this share of its size each way (as the
#: meter's light_change); its colour from pixels inside COLOUR_DN (neither black nor clipped).
SCENE_HAND_MARGIN, COLOUR_DN = 0.5, (10, 250)
#: The light's colour is read on the scene's near-grey pixels (HSV saturation under this), a
#: coloured wall or backdrop left out; not at all where fewer than GREY_MIN_SHARE are.
GREY_SATURATION, GREY_MIN_SHARE = 0.45, 0.05
#: The person below a face, left out of the room: this many face widths each side of the face
#: box, from this many face heights above it (hair) down.
PERSON_SIDE, PERSON_ABOVE = 1.0, 0.5
#: The hand's skin colour from at least this many skin pixels.
MIN_SKIN_PIXELS = 50
#: Brightness over the clip: a reference of this many frames' per-pixel median, ratios read
#: where it lies in RATIO_DN [DN]; ramps tried over spans on a grid of SPAN_STEP of the clip.
REFERENCE_FRAMES, RATIO_DN, SPAN_STEP = 15, (20, 235), 0.1
#: Ratios are read on every this many pixels each way (a median of 19,200 pixels of 307,200).
RATIO_STRIDE = 4
#: Noise from at most this many consecutive pairs of frames (as a plate's); blockiness from
#: every BLOCK_EVERY-th frame.
NOISE_PAIRS, BLOCK_EVERY = 60, 5
#: The smear's autocorrelation is followed this far [px] at most, on the grey smoothed across
#: the motion by a Gaussian of this sigma [px] (the sensor's noise averaged over ~7 px).
SMEAR_MAX_LAG, SMEAR_ACROSS_SIGMA = 40, 2.0
#: The meter's corners: goodFeaturesToTrack quality and spacing [px].
CORNER_QUALITY, CORNER_DISTANCE = 0.01, 3


def grey(frame: np.ndarray) -> np.ndarray:
    """The grey of an RGB frame, as the meter takes it."""
    return cv2.cvtColor(frame, cv2.COLOR_RGB2GRAY)


def blank(frame: np.ndarray) -> bool:
    """Whether ``frame`` is blank (mean grey under BLANK_DN), not a picture of the room."""
    return float(grey(frame).mean()) < BLANK_DN


def scene_mask(shape: tuple[int, ...], box, face=None) -> np.ndarray:
    """(H, W) uint8 mask, 255 on the room: outside the hand's ``box`` (x, y, w, h; None: no
    hand) grown by SCENE_HAND_MARGIN of its size each way, and outside the person under the
    ``face`` box (None: none): PERSON_SIDE face widths each side of it, from PERSON_ABOVE face
    heights above it down to the frame's bottom."""
    mask = np.full(shape[:2], 255, np.uint8)
    for b, side, up, down in ((box, SCENE_HAND_MARGIN, SCENE_HAND_MARGIN, SCENE_HAND_MARGIN),
                              (face, PERSON_SIDE, PERSON_ABOVE, np.inf)):
        if b is not None and np.all(np.isfinite(b)):
            x, y, w, h = (float(v) for v in b)
            x0, y0 = int(max(x - side * w, 0)), int(max(y - up * h, 0))
            y1 = shape[0] if down == np.inf else int(max(y + (1 + down) * h, 0))
            mask[y0:y1, x0:int(max(x + (1 + side) * w, 0))] = 0
    return mask


def scene_colour(frame: np.ndarray, box, face=None) -> tuple[float, np.ndarray]:
    """(mean grey [DN] of the room (:func:`scene_mask`), median RGB (3,) of its near-grey
    pixels (every RATIO_STRIDE-th each way): neither black nor clipped and saturated under
    GREY_SATURATION, the surfaces whose colour is the light's, the median so that a door or a
    lamp leaving them as the light's colour changes does not move it; NaN where fewer than
    GREY_MIN_SHARE of the room are: a coloured backdrop alone does not tell the light's
    colour)."""
    mask = scene_mask(frame.shape, box, face)
    if not cv2.countNonZero(mask):
        return float("nan"), np.full(3, np.nan)
    level = cv2.mean(grey(frame), mask)[0]
    lit = cv2.bitwise_and(cv2.inRange(frame, (COLOUR_DN[0],) * 3, (COLOUR_DN[1],) * 3), mask)
    sat = cv2.cvtColor(frame, cv2.COLOR_RGB2HSV)[..., 1]
    neutral = cv2.bitwise_and(lit, cv2.inRange(sat, 0, int(255 * GREY_SATURATION)))
    if cv2.countNonZero(neutral) < GREY_MIN_SHARE * cv2.countNonZero(mask):
        return float(level), np.full(3, np.nan)
    sub = np.s_[::RATIO_STRIDE, ::RATIO_STRIDE]
    return float(level), np.median(frame[sub][neutral[sub] > 0], axis=0).astype(np.float64)


def hand_rgb(frame: np.ndarray, box) -> np.ndarray:
    """Mean RGB (3,) of the skin in the inner half of the hand's ``box``: its pixels on the
    skin locus, neither black nor clipped (all its pixels where fewer than MIN_SKIN_PIXELS
    are: a light that takes the skin off the locus); NaN without a box."""
    inner = inner_half(box, frame.shape)
    if inner is None:
        return np.full(3, np.nan)
    x0, y0, x1, y1 = inner
    px = frame[y0:y1, x0:x1].reshape(-1, 3).astype(np.float64)
    skin = px[skin_locus_mask(px) & (px.min(1) >= COLOUR_DN[0]) & (px.max(1) <= COLOUR_DN[1])]
    return (skin if len(skin) >= MIN_SKIN_PIXELS else px).mean(0)


def brightness_ratios(greys: list[np.ndarray], boxes: list, face=None) -> np.ndarray:
    """(N,) each grey frame's brightness relative to the clip's: the median, over scene pixels
    (:func:`scene_mask`, the reference lit within RATIO_DN; every RATIO_STRIDE-th pixel each
    way), of its ratio to the per-pixel median of REFERENCE_FRAMES frames: an arm or a person
    moving covers too few pixels to move it."""
    pick = np.unique(np.linspace(0, len(greys) - 1, REFERENCE_FRAMES).round().astype(int))
    sub = np.s_[::RATIO_STRIDE, ::RATIO_STRIDE]
    ref = np.median(np.stack([greys[k][sub] for k in pick]), axis=0).astype(np.float32)
    lit = (ref >= RATIO_DN[0]) & (ref <= RATIO_DN[1])
    out = np.full(len(greys), np.nan)
    for k, (g, box) in enumerate(zip(greys, boxes, strict=True)):
        sel = lit & (scene_mask(g.shape, box, face)[sub] > 0)
        if sel.any():
            out[k] = float(np.median(g[sub][sel] / ref[sel]))
    return out


def ramp_fit(series: np.ndarray) -> tuple[float, float, tuple[float, float], np.ndarray]:
    """(start, end, (span start, span end) as shares of the clip, fitted series): the light's
    ramp (:class:`handsim.world.lighting.LightingTimeline`'s smoothstep) nearest ``series`` in
    least squares, over spans on a SPAN_STEP grid."""
    y = np.asarray(series, np.float64)
    t = np.arange(len(y)) / max(len(y) - 1, 1)
    ok = np.isfinite(y)
    grid = np.round(np.arange(0.0, 1.0 + 1e-9, SPAN_STEP), 6)
    best = (np.inf, float(np.nanmedian(y)), float(np.nanmedian(y)), (0.3, 0.7))
    for a in grid:
        for b in grid[grid > a]:
            r = smoothstep((t - a) / (b - a))
            design = np.stack([1 - r, r], 1)[ok]
            (y0, y1), *_ = np.linalg.lstsq(design, y[ok], rcond=None)
            sse = float(np.sum((design @ (y0, y1) - y[ok]) ** 2))
            if sse < best[0] - 1e-12:
                best = (sse, float(y0), float(y1), (float(a), float(b)))
    _, y0, y1, (a, b) = best
    return y0, y1, (a, b), y0 + (y1 - y0) * smoothstep((t - a) / (b - a))


def noise_mid(greys: list[np.ndarray]) -> float | None:
    """The meter's ``noise_mid`` [DN]: the median over up to NOISE_PAIRS consecutive pairs of
    the temporal noise at mid grey in still flat blocks; None where no pair has such blocks."""
    if len(greys) < 2:
        return None
    starts = np.unique(np.linspace(0, len(greys) - 2, NOISE_PAIRS).round().astype(int))
    mids = [temporal_noise(greys[k], greys[k + 1]).get("mid") for k in starts]
    mids = [m for m in mids if m is not None]
    return float(np.median(mids)) if mids else None


def blockiness(gray: np.ndarray) -> float:
    """How much stronger the grey steps are across JPEG's 8x8 block edges than elsewhere: 1 for
    no grid, more for coarser compression."""
    g = gray.astype(np.float32)
    out = []
    for d in (np.abs(np.diff(g, axis=1)).mean(0), np.abs(np.diff(g, axis=0)).mean(1)):
        per = d[:len(d) // 8 * 8].reshape(-1, 8).mean(0)  # per[7]: between pixels 7 and 8
        out.append(per[7] / max(float(per[:7].mean()), 1e-6))
    return float(np.mean(out))


def smear_width(gray: np.ndarray, direction: np.ndarray) -> float:
    """How far [px] the grey's gradient along unit ``direction`` stays alike with itself along
    it: the lag where its autocorrelation falls to one half. A motion blur of length L spreads
    each edge's gradient over L, so it grows with L, up to the width of the features smeared
    (a finger's, where smears overlap). The grey is first smoothed across the motion only
    (SMEAR_ACROSS_SIGMA), which averages the sensor's noise away and leaves the smear as it is."""
    dx, dy = (float(v) for v in direction)
    g = cv2.filter2D(gray.astype(np.float32), -1, _across_kernel(dx, dy))
    d = cv2.Sobel(g, cv2.CV_32F, 1, 0, ksize=3) * dx + cv2.Sobel(g, cv2.CV_32F, 0, 1, ksize=3) * dy
    d -= d.mean()
    h, w = d.shape
    prev = 1.0
    for lag in range(1, SMEAR_MAX_LAG + 1):
        shift = np.float32([[1, 0, -lag * dx], [0, 1, -lag * dy]])
        s = cv2.warpAffine(d, shift, (w, h), flags=cv2.INTER_LINEAR,
                           borderMode=cv2.BORDER_CONSTANT, borderValue=np.nan)
        ok = np.isfinite(s)
        norm = float(np.sqrt((d[ok] ** 2).sum() * (s[ok] ** 2).sum()))
        if norm <= 0:
            return float("nan")
        c = float((d[ok] * s[ok]).sum()) / norm
        if c < 0.5:
            return lag - 1 + (prev - 0.5) / max(prev - c, 1e-9)
        prev = c
    return float(SMEAR_MAX_LAG)


def _across_kernel(dx: float, dy: float) -> np.ndarray:
    """A normalised Gaussian line kernel of SMEAR_ACROSS_SIGMA [px] across unit (dx, dy)."""
    r = int(np.ceil(3 * SMEAR_ACROSS_SIGMA))
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1].astype(np.float32)
    along, across = xx * dx + yy * dy, -xx * dy + yy * dx
    k = np.exp(-0.5 * (across / SMEAR_ACROSS_SIGMA) ** 2) * np.clip(1 - np.abs(along), 0, 1)
    return (k / k.sum()).astype(np.float32)


def corner_density(gray: np.ndarray, boxes) -> float:
    """The meter's ``corners_background``: corners per 1000 px outside the given boxes."""
    found = cv2.goodFeaturesToTrack(gray, 5000, CORNER_QUALITY, CORNER_DISTANCE)
    pts = np.zeros((0, 2)) if found is None else found.reshape(-1, 2)
    taken = np.zeros(gray.shape, bool)
    for b in boxes:
        if b is not None and np.all(np.isfinite(b)):
            x, y, w, h = (float(v) for v in b)
            taken[int(max(y, 0)):int(max(y + h, 0)), int(max(x, 0)):int(max(x + w, 0))] = True
    free = int((~taken).sum())
    inside = ~taken[pts[:, 1].astype(int), pts[:, 0].astype(int)]
    return 1000.0 * int(inside.sum()) / max(free, 1)


def spread(n: int, count: int) -> np.ndarray:
    """At most ``count`` indices spread evenly over ``n``."""
    return np.unique(np.linspace(0, n - 1, min(count, n)).round().astype(int))


def covered(face: np.ndarray, hand) -> float:
    """The share of the ``face`` box (x, y, w, h) that the ``hand`` box covers (0: no hand)."""
    if hand is None:
        return 0.0
    w = min(face[0] + face[2], hand[0] + hand[2]) - max(face[0], hand[0])
    h = min(face[1] + face[3], hand[1] + hand[3]) - max(face[1], hand[1])
    return float(max(w, 0.0) * max(h, 0.0) / (face[2] * face[3]))


def summary(frames: list[np.ndarray], boxes: list, face=None) -> dict[str, object]:
    """A clip's picture in five numbers, for a twin to be compared with it: ``level`` the
    room's median grey [DN], ``rgb`` (3,) its near-grey surfaces' median colour (NaN where
    under half the frames show them), ``hand`` (3,) the hand's median skin colour (NaN without
    a hand), ``noise`` the meter's noise_mid [DN] (None: not measured); ``boxes`` None where
    the hand is not seen, blank frames left out."""
    keep = [k for k, f in enumerate(frames) if not blank(f)]
    scene = [scene_colour(frames[k], boxes[k], face) for k in keep]
    rgbs = np.array([s[1] for s in scene]).reshape(-1, 3)
    seen = np.isfinite(rgbs).all(1)
    hands = [hand_rgb(frames[k], boxes[k]) for k in keep if boxes[k] is not None]
    return {"level": float(np.nanmedian([s[0] for s in scene])),
            "rgb": np.median(rgbs[seen], 0) if seen.mean() >= 0.5 else np.full(3, np.nan),
            "hand": np.nanmedian(hands, 0) if hands else np.full(3, np.nan),
            "noise": noise_mid([grey(frames[k]) for k in keep]),
            "block": float(np.median([blockiness(grey(frames[k])) for k in keep[::BLOCK_EVERY]]))}
