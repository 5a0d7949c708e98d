"""The other hand of a real two-hand clip, replayed in its twin as the target is.

From the second identity of a two-hand landmark file (:attr:`RealClip.other`): its wrist's path
(landmark 0 where found; short gaps bridged, as a detector drops one of two touching hands;
unseen for longer, lowered below the frame, where a real clip's resting hands lie unseen), its
finger curls, and its palm's direction fitted to the simulator's left or right hand, whichever
the other hand is (the one on the image's right is the user's left); which of the user's hands
the target is; and whether the other hand passes in front of the target: of two hands that
overlap, the one the detector loses is the one behind.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from handsim.eval.twin import fit
from handsim.world.camera import FRAME_H
from handsim.world.other_hand import LAP_BELOW_L
from handsim.world.settings import ROLL_LIMIT_DEG

#: Fewer frames with the other hand found than this: the twin draws no other hand.
MIN_FOUND = 10
#: A gap between sightings this short [frames] is bridged; a longer one is the hand lowered
#: (its wrist LAP_BELOW_L hand lengths below the frame, as a simulated lowered hand's centre).
BRIDGE_FRAMES = 5


@dataclass(frozen=True)
class OtherHand:
    """The twin's keys for the other hand: ``scene`` (other_hand, target) and ``motion``
    (the ``[other_motion]`` table)."""

    scene: dict
    motion: dict


def roll_deg(landmarks: np.ndarray, curl: np.ndarray, hand, left: bool) -> np.ndarray | None:
    """The palm's direction [deg] that lays the simulator's hand over ``landmarks``
    (:func:`~handsim.eval.twin.fit.hand_roll_deg`); a ``left`` hand is fitted mirrored, as the
    simulator draws it (a right hand reflected), and its direction reflected back."""
    if not left:
        return fit.hand_roll_deg(landmarks, curl, hand.shapes, hand.levels)
    mirrored = landmarks * (-1.0, 1.0)
    roll = fit.hand_roll_deg(mirrored, curl, hand.shapes, hand.levels)
    return None if roll is None else 180.0 - roll


def lowered_path(wrist: np.ndarray, length_px: float) -> np.ndarray:
    """(N, 2) the other wrist [px] at every frame: where found; across gaps of at most
    BRIDGE_FRAMES, interpolated; otherwise below the frame under its nearest known place."""
    out = fit.fill_gaps(wrist)
    unseen = ~np.isfinite(wrist).all(1)
    k, n = 0, len(wrist)
    while k < n:
        if not unseen[k]:
            k += 1
            continue
        end = k
        while end < n and unseen[end]:
            end += 1
        if end - k > BRIDGE_FRAMES or k == 0 or end == n:
            out[k:end, 1] = FRAME_H + LAP_BELOW_L * length_px
        k = end
    return out


def in_front(target: np.ndarray, other: np.ndarray) -> bool:
    """Whether the other hand passes in front of the target: over the frames where the two
    hands' last sightings (within BRIDGE_FRAMES) overlap, the target goes unseen more often
    than the other hand does."""
    def last_box(lm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        seen = np.isfinite(lm).all((1, 2))
        box = np.full((len(lm), 4), np.nan)
        box[seen] = np.concatenate([np.nanmin(lm[seen], 1), np.nanmax(lm[seen], 1)], 1)
        k = np.arange(len(lm))
        last = np.maximum.accumulate(np.where(seen, k, -1))
        recent = (last >= 0) & (k - last <= BRIDGE_FRAMES)
        return np.where(recent[:, None], box[np.maximum(last, 0)], np.nan), seen
    (a, seen_a), (b, seen_b) = last_box(target), last_box(other)
    overlap = (a[:, 0] < b[:, 2]) & (b[:, 0] < a[:, 2]) & (a[:, 1] < b[:, 3]) & (b[:, 1] < a[:, 3])
    return int(np.sum(overlap & ~seen_a)) > int(np.sum(overlap & ~seen_b))


def other_hand(clip, hand, length_px: float, notes: list[str]) -> OtherHand | None:
    """The other hand of ``clip`` for its twin, or None (with a note) where there is none to
    replay; ``hand`` is the simulator's (:func:`~handsim.eval.twin.make.simulated_hand`),
    ``length_px`` the twin's hand length in the picture."""
    lm = clip.other
    if lm is None:
        return None
    found = np.isfinite(lm).all((1, 2))
    if found.sum() < MIN_FOUND:
        notes.append(f"the other hand of {clip.name} is found in {int(found.sum())} frames: the "
                     "twin draws none")
        return None
    mine = clip.landmarks[:, 0] if clip.landmarks is not None else clip.centroid
    left = bool(np.nanmedian(lm[found, 0, 0]) > np.nanmedian(mine[:, 0]))  # on the image's right
    curl = fit.curls(fit.finger_measures(lm), hand.levels, hand.measures)
    motion = {"kind": "replay", "path": lowered_path(lm[:, 0], length_px).tolist(),
              "curl": curl.tolist(), "front": 1.0 if clip.landmarks is not None and in_front(
                  clip.landmarks, lm) else 0.0}
    roll = roll_deg(lm, curl, hand, left)
    if roll is not None:
        motion["roll_deg"] = np.clip(roll, -ROLL_LIMIT_DEG, ROLL_LIMIT_DEG).tolist()
    return OtherHand({"other_hand": "moving", "target": "right" if left else "left"}, motion)
