"""The hand's 21 keypoints in the truth: where the hand was drawn, hidden where it covers itself."""

from __future__ import annotations

import csv

import numpy as np

from handsim.cli import main
from handsim.env import HandTrackingEnv
from handsim.render.arm import LayerTruth
from handsim.render.ground_truth import keypoint_visibility
from handsim.render.hand_parts import PALM_PART, finger_part, thumb_part


def _roll(scenario, seed, frames=120):
    env = HandTrackingEnv(scenario)
    _, info = env.reset(seed=seed)
    out = [(info, env.unwrapped.ground_truth()[0])]
    for _ in range(frames - 1):
        _, _, _, _, info = env.step(np.array([320, 240], np.float32))
        out.append((info, env.unwrapped.ground_truth()[0]))
    return out


def test_visible_keypoints_lie_on_the_hand_and_some_hide_in_other_postures(short):
    seen = []
    for info, mask in _roll(short("quick/011", frames=200), 11, 200):
        kp, vis = info["hand_keypoints"], info["hand_keypoints_visible"]
        assert kp.shape == (21, 2) and kp.dtype == np.float64 and vis.shape == (21,)
        x, y = np.floor(kp[vis]).astype(int).T
        assert mask[y, x].all()  # a visible keypoint is on a hand pixel
        seen.append(vis)
    seen = np.array(seen)
    assert seen[0].all()  # the opening posture is open: every keypoint shows
    assert not seen.all()  # fists and pinches hide some knuckles and tips


def test_keypoints_follow_the_anatomy(short):
    info, _ = _roll(short("quick/001", frames=2), 2, 1)[0]
    kp = info["hand_keypoints"]
    wrist, middle_tip = kp[0], kp[12]
    length = np.hypot(*(middle_tip - wrist))
    assert 130 < length < 190  # a 0.18 m hand at 0.65 m is 150-165 px long
    for base in (1, 5, 9, 13, 17):  # each chain runs away from the wrist
        d = np.hypot(*(kp[base:base + 4] - wrist).T)
        assert np.all(np.diff(d) > 0)


def _layer(points, parts):
    return LayerTruth((0, 0), np.zeros_like(parts), (0, 0), np.asarray(points, float), parts)


def test_a_keypoint_under_another_part_or_off_the_frame_is_hidden():
    parts = np.zeros((50, 50), np.uint8)
    parts[:, :] = PALM_PART
    parts[20:30, 20:30] = thumb_part(1)  # the thumb across the palm
    pts = np.full((21, 2), 5.0)
    pts[5] = (25, 25)  # the index MCP (palm / index P1) under the thumb
    pts[0] = (-3, 10)  # the wrist off the frame
    vis = keypoint_visibility(_layer(pts, parts), (40, 40))
    assert not vis[5] and not vis[0]
    pts[5] = (10, 10)
    parts[10, 10] = finger_part(0, 0)
    assert keypoint_visibility(_layer(pts, parts), (40, 40))[5]


def test_render_writes_the_keypoints_csv(tmp_path, short):
    sc = tmp_path / "s.toml"
    sc.write_text('frames = 20\nseed = 3\nperson = "wei"\n')
    assert main(["render", str(sc), "--out", str(tmp_path / "c.mp4"), "--truth",
                 str(tmp_path / "c.csv"), "--keypoints", str(tmp_path / "kp.csv")]) == 0
    rows = list(csv.reader((tmp_path / "kp.csv").read_text().splitlines()))
    assert len(rows) == 21 and len(rows[0]) == 64 and rows[0][:4] == ["frame", "x0", "y0", "v0"]
    env = HandTrackingEnv(str(sc))
    _, info = env.reset(seed=3)
    first = np.array(rows[1][1:], float).reshape(21, 3)
    assert np.allclose(first[:, :2], info["hand_keypoints"], atol=0.006)
    assert (first[:, 2] == info["hand_keypoints_visible"]).all()


def test_phalanges_are_painted_farthest_first():
    from handsim.render.hand_parts import depth_order
    from handsim.world.hand_dimensions import FINGER_LENS

    straight = np.radians([4.0, 10.0, 14.0])  # accumulated flexions
    assert list(depth_order(straight, FINGER_LENS[1])) == [0, 1, 2]
    # A curled finger: the proximal phalanx rises toward the camera and is painted first, the
    # middle one folds back down in front of it; flexed 85 deg at the MCP, the tip tucks in
    # under the middle phalanx, which is painted last.
    for mcp in (50.0, 85.0):
        order = depth_order(np.radians(np.cumsum([mcp, 100.0, 65.0])), FINGER_LENS[1])
        assert order[0] == 0 and (mcp < 80 or list(order) == [0, 2, 1])
