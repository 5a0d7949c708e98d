"""The simulated hard cases: speed, posture, lighting, and corners where real footage has them."""

from __future__ import annotations

import cv2
import numpy as np

from handsim.env import HandTrackingEnv
from handsim.render.labels import FACE_SKIN
from handsim.world.posture import POSTURES
from handsim.world.scenario import load_scenario


def _speeds(name, frames):
    env = HandTrackingEnv(load_scenario(name).with_frames(frames))
    env.reset(seed=1)
    v = []
    for _ in range(frames - 1):
        *_, info = env.step(np.array([1, 1], np.float32))
        v.append(np.hypot(*info["hand_velocity"]))
    return np.array(v)


def test_quick_scenarios_move_at_least_three_times_faster_than_slow_ones():
    # Peaks of 0.5-1.2 m/s against 0.1-0.3 (the bands' middles are 4.25 times apart).
    slow = _speeds("quick/000", 150).mean()
    quick = _speeds("quick/100", 150).mean()
    assert quick >= 3 * slow, (slow, quick)


def test_posture_changes_move_the_finger_joints(short):
    env = HandTrackingEnv(short("quick/010", frames=200))
    env.reset(seed=2)
    scene = env.unwrapped._scene
    assert len(scene.postures) >= 2
    change = scene.postures[1][0]
    while scene.frame < change - 1:
        env.step(np.array([1, 1], np.float32))
    before = scene.rig.joint_angles().copy()
    for _ in range(20):  # ~0.7 s: the damped springs settle on the new targets
        env.step(np.array([1, 1], np.float32))
    after = scene.rig.joint_angles()
    target = POSTURES[scene.postures[1][1]].vector()
    assert np.abs(after - before).max() > np.radians(15)
    assert np.abs(after - target).mean() < np.abs(before - target).mean()


def _skin_brightness(env, frames):
    obs, info = env.reset(seed=0)
    out = []
    for frame in range(frames):
        mask, _ = env.unwrapped.ground_truth()
        out.append(obs[mask].mean() if mask.any() else np.nan)
        if frame < frames - 1:
            obs, *_ = env.step(np.array([1, 1], np.float32))
    return np.array(out)


def test_the_lighting_scenario_changes_skin_brightness_by_a_quarter():
    env = HandTrackingEnv("extra/lighting_change")
    b = _skin_brightness(env, env.scenario.frames)
    start, end = np.nanmedian(b[:60]), np.nanmedian(b[-60:])
    assert end <= 0.75 * start, (start, end)


def test_good_features_to_track_finds_corners_on_the_hand_and_the_face(short):
    """HandVu's corner settings (quality 0.1, 3 px apart) find what KLT needs on both."""
    env = HandTrackingEnv(short("quick/001", frames=30))
    obs, info = env.reset(seed=3)
    for _ in range(10):
        obs, _, _, _, info = env.step(np.array([1, 1], np.float32))
    mask, label = env.unwrapped.ground_truth()
    gray = cv2.cvtColor(obs, cv2.COLOR_RGB2GRAY)

    def corners(region):
        x, y, w, h = cv2.boundingRect(region.astype(np.uint8))
        pts = cv2.goodFeaturesToTrack(gray[y:y + h, x:x + w], 150, 0.1, 3,
                                      mask=region[y:y + h, x:x + w].astype(np.uint8))
        return 0 if pts is None else len(pts)

    assert corners(mask) >= 20
    assert corners(label == FACE_SKIN) >= 10
