"""Factors as numbers: scenario files, the rendered effect, scenarios drawn on reset."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import handsim
from handsim.env import HandTrackingEnv
from handsim.errors import HandsimError, ScenarioError
from handsim.render.labels import ARM_SKIN, CLOTHING
from handsim.world.chromaticity import in_skin_locus
from handsim.world.factors import FACTORS, SKIN_DARK_RGB, SKIN_LIGHT_RGB
from handsim.world.scenario import (
    QUICK_ABOVE_MPS,
    load_scenario,
    parse_scenario,
    scenario_to_dict,
)

BASE = 'frames = 40\nseed = 3\nperson = "wei"\n'


def _load(tmp_path, text):
    (tmp_path / "s.toml").write_text(text)
    return load_scenario(tmp_path / "s.toml")


def test_factors_in_a_scenario_file_set_its_tables(tmp_path):
    s = _load(tmp_path, BASE + "[factors]\nspeed_mps = 1.2\nlight = 0.6\nlight_change = 0.5\n"
              "noise = 3.5\nclutter = 2.6\nsleeve_length = 0.3\nface_crossing = 0.25\n")
    assert s.motion.speed_mps == 1.2 and s.motion.speed_class == "quick"
    assert s.lighting.gain == 0.6 and s.lighting.gain_end == pytest.approx(0.9)
    assert s.camera.noise_sigma == 3.5 and s.scene.clutter == 3
    assert s.sleeve_length == 0.3 and s.type == "101"  # quick, no posture change, short
    assert s.motion.face_crossing == 0.25


@pytest.mark.parametrize("table, message", [
    ("speed_mps = 9.0", r"factor 'speed_mps' must be a number in \[0.05, 4\]"),
    ("wobble = 1", "unknown factor 'wobble'"),
    ("light = true", "must be a number"),
])
def test_bad_factors_are_clean_errors(tmp_path, table, message):
    with pytest.raises(ScenarioError, match=message):
        _load(tmp_path, BASE + "[factors]\n" + table + "\n")


def test_speed_threshold_decides_the_table1_type(tmp_path):
    slow = _load(tmp_path, BASE + f"[motion]\nspeed_mps = {QUICK_ABOVE_MPS}\n")
    quick = _load(tmp_path, BASE + f"[motion]\nspeed_mps = {QUICK_ABOVE_MPS + 0.01}\n")
    assert slow.type[0] == "0" and quick.type[0] == "1"


def test_skin_tones_stay_on_the_locus():
    for t in np.linspace(0, 1, 11):
        rgb = np.array(SKIN_LIGHT_RGB) + (np.array(SKIN_DARK_RGB) - SKIN_LIGHT_RGB) * t
        assert in_skin_locus(rgb)


def _labels(scenario, frames=25):
    env = HandTrackingEnv(scenario)
    env.reset(seed=1)
    for _ in range(frames):
        env.step(np.array([320, 240], np.float32))
    return env.unwrapped.ground_truth()[1]


def test_sleeve_length_moves_the_sleeve_down_the_arm(short):
    counts = {}
    for f in (0.0, 0.5, 1.0):
        label = _labels(short("quick/001", frames=30, sleeve_length=f))
        counts[f] = (int((label == ARM_SKIN).sum()), int((label == CLOTHING).sum()))
    assert counts[0.0][0] > counts[0.5][0] > counts[1.0][0] == 0  # less bare arm
    assert counts[0.0][1] < counts[0.5][1] < counts[1.0][1]  # more sleeve


def test_face_crossing_zero_keeps_the_hand_off_the_face(short):
    def over(c):
        s = short("quick/001", frames=150)
        s = dataclasses.replace(s, motion=dataclasses.replace(s.motion, face_crossing=c))
        env = HandTrackingEnv(s)
        _, info = env.reset(seed=2)
        n = 0
        for _ in range(149):
            _, _, _, _, info = env.step(np.array([320, 240], np.float32))
            n += info["over_face"]
        return n

    assert over(0.0) == 0 and over(1.0) > 10


def test_every_factor_is_documented_and_applies():
    data = scenario_to_dict(load_scenario("quick/001"))
    for name, f in FACTORS.items():
        value = f.sample[0] + 0.3 * (f.sample[1] - f.sample[0])
        s = parse_scenario({**data, "factors": {name: value}}, "test", "x")
        assert s != load_scenario("quick/001"), name
        assert name in handsim.world.factors.__doc__


def test_random_scenarios_on_reset(tmp_path):
    env = gym.make(handsim.RANDOM_ENV_ID)
    obs_a, a = env.reset(seed=7)
    obs_b, b = env.reset(seed=7)
    _, c = env.reset(seed=8)
    assert a["scenario_params"] == b["scenario_params"] and np.array_equal(obs_a, obs_b)
    assert c["scenario_params"] != a["scenario_params"]
    _, d = env.reset(seed=7, options={"factors": {"speed_mps": 2.5, "sleeve_length": 0.0}})
    assert d["scenario_params"]["motion"]["speed_mps"] == 2.5 and d["type"][2] == "1"
    assert d["scenario_params"]["person"] == a["scenario_params"]["person"]  # others kept
    s = parse_scenario(a["scenario_params"], "info", a["scenario"])
    assert scenario_to_dict(s) == a["scenario_params"]
    with pytest.raises(HandsimError, match="unknown factor"):
        env.reset(seed=1, options={"factors": {"wobble": 1}})
    fixed = HandTrackingEnv("quick/001")
    with pytest.raises(HandsimError, match="needs scenario='random'"):
        fixed.reset(seed=1, options={"factors": {"speed_mps": 1.0}})
    assert handsim.sample_scenario(np.random.default_rng(3), frames=50).frames == 50


def test_hull_reward_counts_between_the_fingers():
    env = HandTrackingEnv("quick/011", reward="hull")
    _, info = env.reset(seed=11)
    mask, _ = env.unwrapped.ground_truth()
    import cv2

    hull = cv2.convexHull(cv2.findNonZero(mask.astype(np.uint8)))
    filled = np.zeros(mask.shape, np.uint8)
    cv2.fillConvexPoly(filled, hull, 1)
    inside = cv2.erode(filled, np.ones((5, 5), np.uint8)).astype(bool)  # clear of its edge
    ys, xs = np.nonzero(inside & ~mask)
    assert len(xs)  # some hull pixels are not hand pixels (between the fingers, the thumb)
    gaps = np.stack([xs, ys], 1)[:50] + 0.5
    assert env.hand_contains(gaps, "hull").all()
    assert not env.hand_contains(gaps, "mask").any()
    with pytest.raises(HandsimError, match="reward must be one of"):
        HandTrackingEnv("quick/001", reward="box")
