"""A distorting webcam lens and a hand near it: the picture and its truth move together."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.render.arm import ArmLayer, foreshortened_elbow
from handsim.render.labels import ARM_SKIN, FACE_SKIN
from handsim.world.scenario import parse_scenario
from handsim.world.scene import Scene

ACTION = np.array([320, 240], np.float32)


def _with(scenario, camera=None, **scene):
    out = dataclasses.replace(scenario, scene=dataclasses.replace(scenario.scene, **scene))
    if camera:
        out = dataclasses.replace(out, camera=dataclasses.replace(out.camera, **camera))
    return out


def _corner(k1: float, frames: int = 12):
    """The hand replayed toward the frame's top-left corner, where the lens bends most."""
    path = [[70 + 5 * i, 110 + 3 * i] for i in range(frames)]
    return parse_scenario({"frames": frames, "seed": 1, "person": "wei", "sleeves": "short",
                           "motion": {"kind": "replay", "path": path},
                           "camera": {"distortion": k1}}, "test", "corner")


def _roll(scenario, frames, seed=0):
    """(frame, info, hand mask, label image) of the first ``frames`` frames."""
    env = HandTrackingEnv(scenario)
    obs, info = env.reset(seed=seed)
    out = []
    for k in range(frames):
        mask, label = env.unwrapped.ground_truth()
        out.append((obs, info, mask, label))
        if k < frames - 1:
            obs, _, _, _, info = env.step(ACTION)
    return out


def _near(mask, p) -> bool:
    """Whether a pixel of ``mask`` lies within one pixel of point ``p``."""
    x, y = np.floor(p).astype(int)
    return bool(mask[max(y - 1, 0):y + 2, max(x - 1, 0):x + 2].any())


@pytest.mark.parametrize("k1", [-0.14, -0.07, 0.3])
def test_keypoints_land_on_the_hand_the_lens_draws(k1):
    scenario = _corner(k1)
    bare = _with(scenario, hand=False)
    shown = 0
    for (obs, info, mask, _), (plain, *_) in zip(_roll(scenario, 12), _roll(bare, 12),
                                                  strict=True):
        drawn = (obs != plain).any(2)  # where the hand's layer changed the picture
        for p in info["hand_keypoints"]:
            if 1 <= p[0] < 639 and 1 <= p[1] < 479:
                assert _near(mask, p) and _near(drawn, p), (k1, p)
                shown += 1
    assert shown > 80  # of 252: the corner hand is partly off the frame


def test_a_barrel_lens_pulls_the_hand_and_the_head_toward_the_centre():
    flat, bent = (_roll(_corner(k1), 1)[0] for k1 in (0.0, -0.14))
    centre = np.array([320.0, 240.0])
    for (_, info0, mask0, label0), (_, info1, mask1, label1) in [(flat, bent)]:
        r0 = np.hypot(*(info0["hand_keypoints"] - centre).T)
        r1 = np.hypot(*(info1["hand_keypoints"] - centre).T)
        # The replayed wrist stays where its path puts it in the picture; the hand beyond it
        # is drawn smaller and nearer the centre.
        assert abs(r1[0] - r0[0]) < 1e-6 and np.mean(r1) < np.mean(r0) - 5
        assert mask1.sum() < mask0.sum()  # and shrinks it, far from the centre
        face0, face1 = (np.argwhere(lab == FACE_SKIN).mean(0) for lab in (label0, label1))
        assert np.hypot(*(face1 - centre[::-1])) < np.hypot(*(face0 - centre[::-1]))


def test_a_face_box_stays_where_it_was_measured_through_the_lens(short):
    box = [60.0, 90.0, 110.0, 110.0]  # off-centre, where the lens moves things most
    faces = []
    for k1 in (0.0, -0.14):
        scenario = _with(short("quick/001", frames=2), camera={"distortion": k1}, face_box=box)
        label = _roll(scenario, 1)[0][3]
        faces.append(np.argwhere(label == FACE_SKIN).mean(0))
    assert np.hypot(*(faces[1] - faces[0])) < 3.0  # the drawn head lands on the box either way


def test_a_hint_of_distortion_or_of_depth_draws_what_the_pinhole_draws(short):
    """The lens and the near-hand arm converge to the planar pinhole picture, pixel for pixel
    but for rounding, so neither path offsets anything."""
    base = _with(short("quick/001", frames=8), hand_forward_m=0.0)
    ref = _roll(base, 8)
    for changed in (_with(base, camera={"distortion": 1e-9}), _with(base, hand_forward_m=1e-6)):
        for (o0, i0, m0, l0), (o1, i1, m1, l1) in zip(ref, _roll(changed, 8), strict=True):
            assert np.abs(i1["hand_keypoints"] - i0["hand_keypoints"]).max() < 1e-3
            assert np.mean(o0 != o1) < 0.002 and np.mean(m0 != m1) < 0.001
            assert np.mean(l0 != l1) < 0.002


def test_distortion_is_deterministic():
    a, b = _roll(_corner(-0.14, 6), 6, seed=4), _roll(_corner(-0.14, 6), 6, seed=4)
    for (o0, i0, m0, l0), (o1, i1, m1, l1) in zip(a, b, strict=True):
        assert np.array_equal(o0, o1) and np.array_equal(m0, m1) and np.array_equal(l0, l1)
        assert np.array_equal(i0["hand_keypoints"], i1["hand_keypoints"])


def _scene(short, **scene):
    return Scene(_with(short("quick/001", frames=30), **scene), np.random.default_rng(0))


def test_a_hand_far_before_the_body_shortens_its_forearm_in_the_picture(short):
    scene = _scene(short, hand_length_px=200.0)
    for _ in range(10):
        scene.advance()
    cam, lay, pose = scene.camera, scene.layout, scene.pose
    L = scene.scenario.person.hand_length_m
    wrist = cam.project(pose.wrist[None], lay.hand_depth_m)[0]
    lengths, widths = [], []
    for forward in (0.1, 0.45):  # the same pose, the body this far behind the hand
        at = dataclasses.replace(lay, body_depth_m=lay.hand_depth_m + forward)
        elbow, elbow_gain, _ = foreshortened_elbow(cam, at, pose, L)
        lengths.append(np.hypot(*(elbow - wrist)))
        widths.append(elbow_gain)
    assert lengths[1] < 0.75 * lengths[0]
    assert widths[1] < widths[0] < 1  # the elbow, farther than the wrist, drawn narrower
    planar = np.hypot(*(cam.project(pose.elbow[None], lay.hand_depth_m)[0] - wrist))
    assert lengths[0] < planar


def test_the_drawn_forearm_is_the_foreshortened_one(short):
    """One pose drawn with the body 0.1 m and 0.45 m behind the hand: the bare arm (short
    sleeves) reaches less far from the wrist, and its skin covers the foreshortened elbow."""
    scene = _scene(short, hand_length_px=200.0)
    for _ in range(10):
        scene.advance()
    arm = ArmLayer(scene, np.array([200.0, 150.0, 120.0]), np.random.default_rng(1))
    lay, L = scene.layout, scene.scenario.person.hand_length_m
    reach = {}
    for forward in (0.1, 0.45):
        scene.layout = arm.layout = dataclasses.replace(lay, body_depth_m=lay.hand_depth_m
                                                        + forward)
        truth = arm.draw(np.zeros((480, 640, 3), np.uint8), scene.pose, (0.0, 0.0), (0, 0))
        skin = np.argwhere(truth.label == ARM_SKIN)[:, ::-1] + truth.origin
        reach[forward] = np.hypot(*(skin - truth.keypoints[0]).T).max()
        elbow = foreshortened_elbow(scene.camera, scene.layout, scene.pose, L)[0]
        x, y = np.floor(elbow - truth.origin).astype(int)
        assert truth.label[y, x] == ARM_SKIN
    assert reach[0.45] < 0.8 * reach[0.1]
