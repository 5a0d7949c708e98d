"""The shutter of a clip's camera (``camera.exposure``, its share of the frame time) from the
smear of the moving hand: the hand's smear width along its motion
(:func:`~handsim.eval.twin.picture.smear_width`, on the inner half of its truth box) against its
speed (the truth centroid's motion).

A smear of length L = exposure x speed widens it by about SMEAR_PER_PX x L, up to the width of
the features smeared (a finger's, where smears overlap), so only frames in BLUR_SPEEDS count, and
a hand under BLUR_MIN_HAND_PX across gives none. The width also depends on how the hand is
held and turned as it moves, the same in a clip and its replay: with the twin's scenario, the
clip's smear is read between the twin's at exposures 0 and 1
(:func:`handsim.eval.twin.refine.refine`); without, through the simulator's mean response
(:func:`exposure_for`).
"""

from __future__ import annotations

import numpy as np

from handsim.eval.fidelity.colour_overlap import inner_half
from handsim.eval.twin import picture as pic
from handsim.eval.twin import response as rs

#: Frames where the hand moved less than BLUR_STILL_PX [px/frame] give the still width; those
#: in BLUR_SPEEDS [px/frame] the exposure; fewer than BLUR_MIN_FRAMES of them: none.
BLUR_STILL_PX, BLUR_SPEEDS, BLUR_MIN_FRAMES = 2.0, (2.0, 16.0), 5
#: A hand narrower than this [px, the median of its truth box's shorter side] smears over
#: features too small to widen (a 60-px hand's fingers are 5 px wide): no exposure measured.
BLUR_MIN_HAND_PX = 80.0


def smears(greys, box: np.ndarray, centroid: np.ndarray, visible: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(frames, smear widths [px], speeds [px/frame]) of the frames whose truth sees the hand
    in them and the one before, still (under BLUR_STILL_PX) or moving in BLUR_SPEEDS, along
    the truth centroid's motion; ``greys``: every frame's grey (None: not measured)."""
    index, widths, speeds = [], [], []
    for k in range(1, len(greys)):
        if greys[k] is None or not (visible[k] > 0 and visible[k - 1] > 0):
            continue
        motion = np.asarray(centroid[k] - centroid[k - 1], np.float64)
        speed = float(np.hypot(*motion))
        inner = inner_half(box[k], greys[k].shape)
        if inner is None or not np.isfinite(speed) or speed == 0 or (
                BLUR_STILL_PX <= speed < BLUR_SPEEDS[0] or speed > BLUR_SPEEDS[1]):
            continue
        x0, y0, x1, y1 = inner
        index.append(k)
        widths.append(pic.smear_width(greys[k][y0:y1, x0:x1], motion / speed))
        speeds.append(speed)
    return np.array(index, int), np.array(widths), np.array(speeds)


def exposure_for(widths: np.ndarray, speeds: np.ndarray) -> float | None:
    """The exposure whose smear (speed x exposure) widens the hand's smear width as measured,
    through the simulator's mean response: least squares of width - still width =
    SMEAR_PER_PX x exposure x speed over the moving frames, the still width the clip's own (or
    SMEAR_BASE_PX without BLUR_MIN_FRAMES still frames); None without BLUR_MIN_FRAMES moving."""
    w, v = np.asarray(widths, np.float64), np.asarray(speeds, np.float64)
    ok = np.isfinite(w) & np.isfinite(v)
    w, v = w[ok], v[ok]
    still = v < BLUR_STILL_PX
    base = float(np.median(w[still])) if still.sum() >= BLUR_MIN_FRAMES else rs.SMEAR_BASE_PX
    sel = (v >= BLUR_SPEEDS[0]) & (v <= BLUR_SPEEDS[1])
    if sel.sum() < BLUR_MIN_FRAMES:
        return None
    return float(np.sum((w[sel] - base) * v[sel]) / (rs.SMEAR_PER_PX * np.sum(v[sel] ** 2)))


def too_small(clip, notes: list[str]) -> bool:
    """Whether the clip's hand is under BLUR_MIN_HAND_PX across (the median of its truth box's
    shorter side), too small to show the shutter; with a note if it is."""
    seen = clip.visible > 0
    size = float(np.median(np.min(clip.box[seen, 2:], axis=1))) if seen.any() else 0.0
    if size < BLUR_MIN_HAND_PX:
        notes.append(f"the hand is {size:.0f} px across, under {BLUR_MIN_HAND_PX:.0f}: too small "
                     "for its smear to show the shutter; not measured")
    return size < BLUR_MIN_HAND_PX


def exposure(clip, greys, notes: list[str]) -> float | None:
    """The clip's exposure through the simulator's mean response (:func:`exposure_for`), or
    None with a note; ``greys``: every frame's grey (None: left out)."""
    if too_small(clip, notes):
        return None
    _, widths, speeds = smears(greys, clip.box, clip.centroid, clip.visible)
    found = exposure_for(widths, speeds)
    if found is None:
        notes.append(f"fewer than {BLUR_MIN_FRAMES} frames with the hand moving "
                     f"{BLUR_SPEEDS[0]:g}-{BLUR_SPEEDS[1]:g} px a frame: the shutter not measured")
    return found
