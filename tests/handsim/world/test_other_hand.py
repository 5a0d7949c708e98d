"""The user's other hand in the world: a left hand on the body's other side, planned about the
target's path, without changing the target's own motion."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.errors import ScenarioError
from handsim.render.labels import BACKGROUND, FACE_SKIN, OTHER_SKIN
from handsim.world.mirror import mirror_pose
from handsim.world.other_hand import Places, other_hand_plan
from handsim.world.sampling import sample_scenario
from handsim.world.scenario import load_scenario, parse_scenario, scenario_to_dict
from handsim.world.scene import Scene
from handsim.world.settings import OtherMotion


def _two(scenario, mode="moving", motion=None, **scene):
    return dataclasses.replace(scenario, other_motion=motion,
                               scene=dataclasses.replace(scenario.scene, other_hand=mode,
                                                         **scene))


def _thumb_side(pose) -> float:
    """> 0 where the thumb's tip lies counter-clockwise of the palm's axis (wrist to fingers,
    x right, y up): a left hand seen palm-on; < 0 a right one."""
    axis = np.array([np.cos(pose.palm_angle), np.sin(pose.palm_angle)])
    v = pose.thumb[-1] - pose.wrist
    return float(axis[0] * v[1] - axis[1] * v[0])


def test_the_other_hand_is_a_left_hand_with_its_thumb_toward_the_body(short):
    scene = Scene(_two(short("quick/001", frames=20), "still"), np.random.default_rng(0))
    for _ in range(10):
        scene.advance()
    right, left = scene.pose, scene.other.pose
    face_x = scene.layout.face_hand_m[0]
    assert right.wrist[0] < face_x < left.wrist[0]  # each on its own side of the face
    assert (right.handedness, left.handedness) == (1, -1)
    # Palm-on, fingers up, the right hand's thumb points to the image's right (toward the
    # face), the left hand's to the image's left.
    assert _thumb_side(right) < 0 < _thumb_side(left)


def test_mirroring_twice_gives_the_pose_back(short):
    pose = Scene(short("quick/001", frames=5), np.random.default_rng(1)).pose
    back = mirror_pose(mirror_pose(pose, 0.3), 0.3)
    for f in ("wrist", "palm", "fingers", "thumb", "elbow", "shoulder", "joint_angles"):
        np.testing.assert_allclose(getattr(back, f), getattr(pose, f), atol=1e-12)
    assert back.palm_angle == pytest.approx(pose.palm_angle) and back.handedness == 1


def test_adding_or_changing_the_other_hand_leaves_the_room_as_it_was(short):
    """Frames with and without the other hand, or with it doing otherwise, differ only where
    a hand or arm is drawn (and its anti-aliased edge): the room, the user and the noise are
    the same."""
    base = short("quick/001", frames=8)
    runs = [base, _two(base, "still"), _two(base, motion=OtherMotion(in_view=0.9, kind="meet"))]
    frames = []
    for scenario in runs:
        env = HandTrackingEnv(scenario)
        obs, _ = env.reset(seed=4)
        for _ in range(5):
            obs, *_ = env.step(np.array([320, 240], np.float32))
        label = env.ground_truth()[1]
        free = np.isin(label, (BACKGROUND, FACE_SKIN, OTHER_SKIN)).astype(np.uint8)
        frames.append((obs, cv2.erode(free, np.ones((5, 5), np.uint8)).astype(bool)))
    (first, free), *rest = frames
    for obs, still in rest:
        both = free & still
        assert both.mean() > 0.5 and np.array_equal(first[both], obs[both])


def test_adding_the_other_hand_leaves_the_target_s_motion_as_it_was(short):
    one = Scene(short("quick/011", frames=40), np.random.default_rng(3))
    two = Scene(_two(short("quick/011", frames=40)), np.random.default_rng(3))
    for _ in range(39):
        np.testing.assert_array_equal(one.pose.keypoints(), two.pose.keypoints())
        one.advance()
        two.advance()
    assert one.posture == two.posture


def test_a_left_target_moves_on_the_image_s_right_with_a_right_hand_beside_it(short):
    scene = Scene(_two(short("quick/001", frames=10), "still", target="left"),
                  np.random.default_rng(0))
    face_x = scene.layout.face_hand_m[0]
    assert scene.pose.handedness == -1 and scene.pose.wrist[0] > face_x
    assert scene.other.pose.handedness == 1 and scene.other.pose.wrist[0] < face_x


def _plan(motion, n=3000, dt=1 / 240, seed=0):
    target = np.column_stack([np.linspace(-0.2, 0.2, n), np.full(n, 0.0)])
    chest = np.array([0.06, -0.3])
    places = Places(chest=chest, home=chest, lap=np.array([0.06, -0.8]),
                    face=np.array([0.11, 0.0]))
    return other_hand_plan(motion, False, target, places, 0.07, (0.3, 0.5), dt,
                           np.random.default_rng(seed)), target


def _in_view_share(short, in_view: float) -> float:
    """The share of frames any of the other hand's keypoints is inside the picture."""
    scene = Scene(_two(short("quick/001", frames=300), motion=OtherMotion(in_view=in_view)),
                  np.random.default_rng(2))
    seen = []
    for _ in range(299):
        px = scene.camera.project(scene.other.pose.keypoints(), scene.layout.hand_depth_m)
        seen.append(bool(((px >= 0) & (px < (640, 480))).all(1).any()))
        scene.advance()
    return float(np.mean(seen))


def test_the_other_hand_is_raised_for_its_share_of_the_clip(short):
    shares = [_in_view_share(short, v) for v in (0.0, 0.3, 0.6, 1.0)]
    assert shares[0] == 0 and shares[-1] == 1.0
    assert 0.15 < shares[1] < 0.3 + 1e-9 and 0.45 < shares[2] < 0.6 + 1e-9, shares


def test_crossings_reach_the_target_s_far_side_and_meetings_stop_beside_it():
    plan, target = _plan(OtherMotion(in_view=1.0, kind="cross", gap_hw=0.0))
    past = plan.centre[:, 0] - target[:, 0]
    assert past.min() < -1.5 * 0.07 and past.max() > 0  # both sides of the target
    plan, target = _plan(OtherMotion(in_view=1.0, kind="meet", gap_hw=0.5))
    gap = np.hypot(*(plan.centre - target).T) / 0.07
    assert 0.4 < gap.min() < 0.6


def test_the_front_share_says_which_hand_passes_in_front():
    assert _plan(OtherMotion(kind="cross", front=1.0))[0].front.any()
    assert not _plan(OtherMotion(kind="cross", front=0.0))[0].front.any()


def test_other_hand_keys_and_factors_validate_in_one_line():
    base = scenario_to_dict(load_scenario("quick/001"))
    with pytest.raises(ScenarioError, match="needs scene.other_hand"):
        parse_scenario({**base, "other_motion": {"kind": "cross"}}, "x.toml", "x")
    with pytest.raises(ScenarioError, match="other_hand.*must be one of"):
        parse_scenario({**base, "scene": {"other_hand": "both"}}, "x.toml", "x")
    s = parse_scenario({**base, "factors": {"other_hand_gap_hw": 0.5}}, "x.toml", "x")
    assert s.scene.other_hand == "moving" and s.other_motion.gap_hw == 0.5
    s = parse_scenario({**base, "factors": {"other_hand_gap_hw": 0.5,
                                            "other_hand_in_view": 0.0}}, "x.toml", "x")
    assert s.scene.other_hand == "off" and s.other_motion is None
    still = {**base, "scene": {"other_hand": "still"}}
    with pytest.raises(ScenarioError, match="moving other hand"):
        parse_scenario({**still, "factors": {"other_hand_gap_hw": 0.5}}, "x.toml", "x")


def test_random_scenarios_draw_the_other_hand_apart_from_everything_else():
    without = sample_scenario(np.random.default_rng(4), other_hand=False)
    with_it = sample_scenario(np.random.default_rng(4), other_hand=True)
    assert without.scene.other_hand == "off" and with_it.scene.other_hand == "moving"
    plain = dataclasses.replace(with_it, name=without.name, other_motion=None,
                                scene=dataclasses.replace(with_it.scene, other_hand="off"))
    assert plain == without
    drawn = [sample_scenario(np.random.default_rng(s)).scene.other_hand for s in range(40)]
    assert 10 <= drawn.count("moving") <= 30
