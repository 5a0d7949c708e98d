"""Two hands drawn in depth order: each hand's truth is what the frame shows of it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.render.labels import HAND, OTHER_HAND
from handsim.world.settings import OtherMotion

ACTION = np.array([320, 240], np.float32)
#: A target crossing the face slowly and the other hand crossing over it, often.
CROSSING = OtherMotion(kind="cross", in_view=1.0, gap_hw=0.0, pause_s=(0.1, 0.2))


def _two(scenario, motion=CROSSING, **scene):
    return dataclasses.replace(scenario, other_motion=motion,
                               scene=dataclasses.replace(scenario.scene, other_hand="moving",
                                                         **scene))


def _frames(scenario, n, seed=0):
    env = HandTrackingEnv(scenario)
    obs, info = env.reset(seed=seed)
    for k in range(n):
        yield env, obs, info
        if k < n - 1:
            obs, _, _, _, info = env.step(ACTION)


def _overlapping(info) -> bool:
    a, b = info["hand_bbox"], info["other_hand_bbox"]
    return bool(a[2] and b[2] and a[0] < b[0] + b[2] and b[0] < a[0] + a[2]
                and a[1] < b[1] + b[3] and b[1] < a[1] + a[3])


def _inside(box) -> bool:
    x, y, w, h = box
    return bool(w and x > 0 and y > 0 and x + w < 640 and y + h < 480)


@pytest.mark.parametrize("front", [1.0, 0.0])
def test_the_hand_behind_loses_what_the_hand_in_front_covers(short, front):
    scenario = _two(short("quick/001", frames=150), dataclasses.replace(CROSSING, front=front))
    ahead, behind = ("other_hand_", "hand_") if front else ("hand_", "other_hand_")
    hidden = 0
    for env, _, info in _frames(scenario, 150):
        mask, label = env.ground_truth()
        other = env.other_hand_mask()
        assert not (mask & other).any()  # a pixel shows one hand at most
        assert np.array_equal(label == HAND, mask) and np.array_equal(label == OTHER_HAND, other)
        if _overlapping(info) and _inside(info[f"{ahead}bbox"]):
            assert info[f"{ahead}visible_fraction"] == 1.0  # nothing hides the hand in front
        if _overlapping(info) and _inside(info[f"{behind}bbox"]) \
                and info[f"{behind}visible_fraction"] < 1.0:
            hidden += 1  # the hand behind, inside the frame, yet partly hidden
    assert hidden >= 3


def test_without_the_other_hand_info_has_no_other_hand_keys(short):
    env, _, info = next(_frames(short("quick/001", frames=3), 1))
    assert not any(k.startswith("other_hand") for k in info)
    assert not env.other_hand_mask().any()


def test_the_other_hand_out_of_view_is_placed_not_nan(short):
    scenario = _two(short("quick/001", frames=20), OtherMotion(in_view=0.2))
    for _, _, info in _frames(scenario, 20):
        assert np.all(np.isfinite(info["other_hand_centroid"]))
        if info["other_hand_visible_fraction"] == 0:
            assert info["other_hand_centroid"][1] > 480  # in the lap, below the frame
            assert not info["other_hand_keypoints_visible"].any()


def test_without_the_hands_neither_is_drawn_but_both_are_placed(short):
    scenario = _two(short("quick/001", frames=5), hand=False)
    for env, _, info in _frames(scenario, 5):
        assert info["hand_visible_fraction"] == 0 and info["other_hand_visible_fraction"] == 0
        assert np.isfinite(info["other_hand_keypoints"]).all()
        assert not (env.ground_truth()[1] == OTHER_HAND).any()


def test_two_hand_episodes_repeat_bit_for_bit(short):
    scenario = _two(short("quick/111", frames=40))
    runs = [[(obs.tobytes(), info["other_hand_keypoints"].tobytes())
             for _, obs, info in _frames(scenario, 40, seed=5)] for _ in range(2)]
    assert runs[0] == runs[1]
