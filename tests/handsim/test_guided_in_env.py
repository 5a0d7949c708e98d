"""The default tracker on the simulator's hard cases, scored by the env's own reward (the
action inside the hand's hull)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import tracker
from handsim.world.scenario import load_scenario


def test_a_hand_half_out_of_the_top_edge_is_held_above_its_bare_forearm():
    # table1/101-4, seed 1104: the hand goes up past the frame's top edge, 70 % out of view at
    # frame 46. A re-centring step over the whole window would pull the output onto the wrist
    # below it (off the hand at frames 46 and 47); taken against the edge, it stays on the hand.
    env = gym.make("handsim/HandTracking-v1", scenario=load_scenario("table1/101-4"))
    obs, info = env.reset(seed=1104)
    t = tracker.make(tracker.DEFAULT)
    t.init(obs, tuple(info["hand_bbox"]))
    obs, _, _, _, info = env.step(np.array(info["hand_centroid"], np.float32))
    seen = []
    for _ in range(2, 48):
        r = t.update(obs)
        obs, reward, _, _, info = env.step(np.array(r.centroid, np.float32))
        seen.append((reward, info["hand_visible_fraction"]))
    assert min(v for _, v in seen) < 0.35          # the hand did go mostly out of view
    assert all(reward == 1.0 for reward, _ in seen)
