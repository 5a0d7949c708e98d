"""Ground truth: the mask is where the hand was drawn, and the rest follows from the mask."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np

from handsim.env import HandTrackingEnv
from handsim.render.labels import ARM_SKIN, FACE_SKIN, HAND
from handsim.world.settings import CameraConfig, Lighting


def _roll_to(env, frames):
    obs, info = env.reset(seed=4)
    for _ in range(frames):
        obs, _, _, _, info = env.step(np.array([320, 240], np.float32))
    return obs, info


def test_mask_is_exactly_where_the_hand_was_drawn(short):
    """On a black world without noise or light changes, drawn pixels are the arm and hand."""
    sc = short("quick/000", frames=40, camera=CameraConfig(noise_sigma=0.0, exposure=0.0),
               lighting=Lighting(drift=0.0, flicker=0.0, temperature_k=5500.0))
    env = HandTrackingEnv(sc)
    env.reset(seed=4)
    r = env.unwrapped._renderer.static
    r.base[...] = 0
    r.base_label[...] = 0
    r.head = dataclasses.replace(r.head, rgba=np.zeros_like(r.head.rgba))
    r._head_cache.clear()
    for _ in range(30):
        obs, _, _, _, info = env.step(np.array([1, 1], np.float32))
    mask, label = env.unwrapped.ground_truth()
    drawn = obs.max(axis=2) > 0
    layer = (label == HAND) | (label == ARM_SKIN) | (label == 5)
    interior = cv2.erode(mask.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    assert interior.sum() > 2000
    assert drawn[interior].all()  # every hand pixel was painted
    # OpenCV's anti-aliasing of thick strokes spreads up to 2 px beyond the hard edge.
    grown = cv2.dilate(layer.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    assert not (drawn & ~grown).any()  # nothing was painted outside the arm and hand
    assert np.array_equal(mask, label == HAND)


def test_centroid_box_and_visibility_follow_from_the_mask(short):
    env = HandTrackingEnv(short("quick/001", frames=80))
    _, info = _roll_to(env, 60)
    mask, _ = env.unwrapped.ground_truth()
    ys, xs = np.nonzero(mask)
    np.testing.assert_allclose(info["hand_centroid"], [xs.mean(), ys.mean()], atol=1e-6)
    x, y, w, h = info["hand_bbox"]
    assert (x, y, x + w - 1, y + h - 1) == (xs.min(), ys.min(), xs.max(), ys.max())
    assert 0 < info["hand_visible_fraction"] <= 1


def test_the_hand_occludes_the_face_when_over_face(short):
    env = HandTrackingEnv(short("quick/000", frames=300))
    obs, info = env.reset(seed=0)
    seen = 0
    for _ in range(299):
        obs, _, _, _, info = env.step(np.array([1, 1], np.float32))
        if not info["over_face"]:
            continue
        seen += 1
        mask, label = env.unwrapped.ground_truth()
        behind = env.unwrapped._renderer.background_crop(env.unwrapped._layer.head_offset,
                                                         0, 0, 640, 480)
        covered = mask & (behind == FACE_SKIN)
        assert covered.sum() >= 0.1 * mask.sum()
        assert (label[covered] == HAND).all()  # the hand, not the face, is seen there
    assert seen >= 10


def test_long_sleeves_show_no_arm_skin_and_short_sleeves_do(short):
    counts = {}
    for sleeves in ("long", "short"):
        env = HandTrackingEnv(short("quick/000", frames=40, sleeves=sleeves))
        _roll_to(env, 30)
        _, label = env.unwrapped.ground_truth()
        counts[sleeves] = int((label == ARM_SKIN).sum())
    assert counts["long"] == 0
    assert counts["short"] > 3000


def test_a_hand_outside_the_frame_is_drawn_in_its_unclipped_truth_only():
    # The arm in view, the whole hand past the frame's edge: nothing of the hand is drawn into
    # the frame, its label canvas still holds it, and drawing does not fail.
    env = HandTrackingEnv("quick/001")
    env.reset(seed=1)
    scene, renderer = env.unwrapped._scene, env.unwrapped._renderer
    pose = scene.pose
    far = np.array([0.0, -2.0])  # [m] down the hand plane, far below the frame
    away = dataclasses.replace(pose, wrist=pose.wrist + far, palm=pose.palm + far,
                               fingers=pose.fingers + far, thumb=pose.thumb + far)
    frame = np.zeros((480, 640, 3), np.uint8)
    layer = renderer.arm.draw(frame, away, (0.0, 0.0), (0, 0))
    assert (layer.label == HAND).any()
    assert layer.origin[1] + np.flatnonzero((layer.label == HAND).any(axis=1)).min() >= 480
