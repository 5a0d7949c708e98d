"""The simulated hard cases: speed, posture, lighting, and corners where real footage has them."""

from __future__ import annotations

import dataclasses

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


def _lighting_change(**camera):
    """extra/lighting_change cut to 270 frames: the change (35-60 % of the clip) ends 1.6 s
    before the last 60 frames, which the first 60 are compared with."""
    s = load_scenario("extra/lighting_change").with_frames(270)
    return dataclasses.replace(s, camera=dataclasses.replace(s.camera, **camera))


def test_a_light_change_warms_the_skin_and_the_camera_restores_its_brightness():
    env = HandTrackingEnv(_lighting_change())
    obs, info = env.reset(seed=0)
    b, r, exposure = [], [], []
    for frame in range(env.scenario.frames):
        mask = env.unwrapped.hand_mask()
        if mask.any():
            px = obs[mask].astype(float)
            b.append(px.mean())
            r.append((px[:, 0] / px.sum(1)).mean())
        exposure.append(info["camera_exposure"])
        if frame < env.scenario.frames - 1:
            obs, _, _, _, info = env.step(np.array([1, 1], np.float32))
    b, r = np.array(b), np.array(r)
    assert abs(np.median(b[-60:]) - np.median(b[:60])) < 0.1 * np.median(b[:60])
    assert np.median(r[-60:]) > np.median(r[:60]) + 0.01  # warmer light, only partly corrected
    assert exposure[-1] > 1.5 * exposure[0]  # bought with a longer exposure: more blur


def test_without_auto_exposure_the_light_change_darkens_the_skin_by_a_quarter():
    s = _lighting_change(auto_exposure=False)
    env = HandTrackingEnv(s)
    b = _skin_brightness(env, s.frames)
    start, end = np.nanmedian(b[:60]), np.nanmedian(b[-60:])
    assert end <= 0.75 * start, (start, end)


def test_good_features_to_track_finds_corners_on_the_hand_and_the_face(short):
    """HandVu's corner settings (quality 0.1, 3 px apart) find what KLT needs on both: on
    real clips' hand boxes a median of 11 to 43 such corners, on smooth skin mostly at the
    outline and the folds."""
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

    assert corners(mask) >= 12
    assert corners(label == FACE_SKIN) >= 10
