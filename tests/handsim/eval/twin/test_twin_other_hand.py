"""A twin of a two-hand clip replays both hands: the other hand from the second identity of
its ``NAME.hands.csv``, as the left or right hand it is, in front of the target or behind."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.eval.formats.clip_writer import render_clip
from handsim.eval.twin.clip import read_clip
from handsim.eval.twin.make import make_twin
from handsim.eval.twin.other import in_front, lowered_path
from handsim.eval.twin.writer import to_toml
from handsim.world.camera import FRAME_H
from handsim.world.scenario import load_scenario, parse_scenario

N = 45


def _keypoints(scenario, seed):
    env = HandTrackingEnv(scenario)
    _, info = env.reset(seed=seed)
    infos = [info]
    for _ in range(scenario.frames - 1):
        infos.append(env.step(np.array([320, 240], np.float32))[-1])
    return infos


@pytest.mark.slow
def test_a_twin_of_a_two_hand_clip_replays_the_other_hand_too(tmp_path, hand):
    base = load_scenario("quick/001")
    source = dataclasses.replace(base, frames=N, scene=dataclasses.replace(
        base.scene, other_hand="still"))
    video, truth, hands = tmp_path / "c.mp4", tmp_path / "c.truth.csv", tmp_path / "c.hands.csv"
    render_clip(HandTrackingEnv(source), 3, video, truth, None, hands=hands)
    clip = read_clip(str(video), truth, hands)
    assert clip.other is not None and np.isfinite(clip.other).all((1, 2)).sum() > N / 2
    twin = make_twin(clip, hand=hand)
    s = parse_scenario(twin.scenario, "twin", "twin")
    assert (s.scene.other_hand, s.scene.target, s.other_motion.kind) == ("moving", "right",
                                                                         "replay")
    assert "other_motion" in to_toml(twin.scenario)
    source_kp = np.array([i["other_hand_keypoints"] for i in _keypoints(source, 3)])
    twin_kp = np.array([i["other_hand_keypoints"] for i in _keypoints(s, s.seed)])
    width = np.median(np.hypot(*(source_kp[:, 5] - source_kp[:, 17]).T))
    seen = np.isfinite(clip.other).all((1, 2))
    error = np.hypot(*(twin_kp.mean(1) - source_kp.mean(1))[seen].T) / width
    assert np.median(error) < 0.3, error  # its place, in hand widths
    left = twin_kp[seen, 4, 0] < twin_kp[seen, 20, 0]  # thumb toward the body: image left
    assert left.mean() > 0.8


def test_an_other_hand_unseen_for_long_is_lowered_and_a_short_gap_is_bridged():
    wrist = np.tile([[400.0, 300.0]], (20, 1))
    wrist[3:5] = np.nan  # two frames: bridged
    wrist[10:20] = np.nan  # the rest of the clip: lowered
    path = lowered_path(wrist, 100.0)
    assert np.allclose(path[3:5], [400, 300])
    assert np.allclose(path[10:, 1], FRAME_H + 70.0) and np.allclose(path[10:, 0], 400)


def test_the_hand_a_detector_loses_while_they_overlap_is_the_one_behind():
    def hand(x, n=12):
        return np.tile(np.stack([np.linspace(x, x + 50, 21), np.linspace(100, 150, 21)], 1),
                       (n, 1, 1))
    target, other = hand(100.0), hand(120.0)
    other[5:9] = np.nan  # the other one goes unseen as they overlap: it is behind
    assert not in_front(target, other)
    target, other = hand(100.0), hand(120.0)
    target[5:9] = np.nan
    assert in_front(target, other)
