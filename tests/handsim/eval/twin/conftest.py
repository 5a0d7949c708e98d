"""What the twin tests share: the simulator's hand measured once, and a synthetic real clip."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from handsim.eval.twin import fit
from handsim.eval.twin.clip import RealClip
from handsim.eval.twin.make import simulated_hand

#: The synthetic clip's hand colour (RGB, on the skin locus) and length [px].
SKIN, HAND_PX = (200, 150, 125), 140.0


@pytest.fixture(scope="session")
def hand():
    return simulated_hand()


def _synthetic_clip(hand, frames: int) -> RealClip:
    """A clip of a skin-coloured hand (the simulator's own shape, drawn flat) moving right over
    a grey wall, no face; its truth and landmarks as the outside detector gives them, one frame
    (5) missed."""
    lm, imgs = [], []
    rng = np.random.default_rng(0)
    for k in range(frames):
        shape = fit.hand_template(hand.shapes, hand.levels, np.full(5, 0.3 * (k % 3)))
        a = math.radians(80 + k)
        rot = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
        kp = np.array([200.0 + 6 * k, 380.0]) + (shape @ rot) * HAND_PX * (1, -1)
        img = np.clip(rng.normal(120, 2, (480, 640, 3)), 0, 255).astype(np.uint8)
        cv2.fillConvexPoly(img, cv2.convexHull(np.round(kp).astype(np.int32)), SKIN)
        lm.append(kp)
        imgs.append(img)
    lm = np.array(lm)
    lm[min(5, frames - 1)] = np.nan
    box = np.concatenate([lm.min(1), lm.max(1) - lm.min(1)], 1)
    visible = np.isfinite(box).all(1).astype(float)
    return RealClip("synthetic", "synthetic", 30.0, tuple(imgs), lm.mean(1), box, visible, lm)


@pytest.fixture(scope="session")
def synthetic_clip(hand):
    """``synthetic_clip(frames)``: the synthetic clip (:func:`_synthetic_clip`)."""
    return lambda frames: _synthetic_clip(hand, frames)


@pytest.fixture
def clip_folder(tmp_path, synthetic_clip):
    """``clip_folder(frames)``: the synthetic clip written as a frame folder with its truth
    and landmarks.csv, as the shared real clips are."""

    def write(frames: int = 12):
        clip = synthetic_clip(frames)
        folder = tmp_path / "clip"
        folder.mkdir()
        truth = ["frame,cx,cy,x,y,w,h,visible"]
        marks = ["file,detected,handedness,score," + ",".join(f"x{k},y{k}" for k in range(21))]
        for k, img in enumerate(clip.frames):
            name = f"{k + 1:06d}.png"
            cv2.imwrite(str(folder / name), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
            if clip.visible[k] > 0:
                (cx, cy), (x, y, w, h) = clip.centroid[k], clip.box[k]
                truth.append(f"{k},{cx},{cy},{x},{y},{w},{h},1")
                kp = ",".join(f"{v:.2f}" for v in clip.landmarks[k].ravel())
                marks.append(f"{name},1,Right,0.9,{kp}")
            else:
                truth.append(f"{k},,,,,,,0")
                marks.append(f"{name},0,,," + "," * 41)
        (folder / "truth.csv").write_text("\n".join(truth) + "\n")
        (folder / "landmarks.csv").write_text("\n".join(marks) + "\n")
        return folder

    return write
