"""The Gymnasium contract: registration, the checker, determinism, spaces and errors."""

from __future__ import annotations

import hashlib
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import handsim
from handsim.env import HandTrackingEnv

# The issue fixes the action space in pixels, Box([0, 0], [640, 480]); the checker's one advice
# for such a space (normalise it to [-1, 1] for RL training) is the only warning tolerated.
NORMALISATION_ADVICE = ".*symmetric and normalized space.*"


def _ids():
    return [i for i in gym.registry if i.startswith("handsim/")]


@pytest.mark.parametrize("env_id", _ids())
def test_check_env_passes_on_every_registered_id(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=NORMALISATION_ADVICE)
        check_env(env.unwrapped)
    env.close()


@pytest.mark.parametrize("scenario", ["two_hands/006", "two_hands/007"])
def test_check_env_passes_with_the_other_hand_lowered_or_as_the_target(scenario):
    env = gym.make(handsim.ENV_ID, scenario=scenario, render_mode="rgb_array")  # 006 starts
    with warnings.catch_warnings():  # with the other hand in the lap
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=NORMALISATION_ADVICE)
        check_env(env.unwrapped)
    env.close()


def test_registration_is_idempotent_and_module_prefixed_make_works():
    handsim._register_envs()
    handsim._register_envs()
    env = gym.make("handsim:handsim/HandTracking-v1", scenario="quick/000")
    obs, info = env.reset(seed=0)
    assert obs.shape == (480, 640, 3) and obs.dtype == np.uint8
    assert info["scenario"] == "quick/000" and info["type"] == "000"


def _roll(env, steps, seed):
    obs, info = env.reset(seed=seed)
    out = [(obs, info)]
    for _ in range(steps):
        c = info["hand_centroid"]
        action = np.nan_to_num(c, nan=1.0).astype(np.float32)
        obs, r, term, trunc, info = env.step(action)
        out.append((obs, info))
    return out


def _same(a, b):
    for (oa, ia), (ob, ib) in zip(a, b, strict=True):
        assert np.array_equal(oa, ob)
        assert ia.keys() == ib.keys()
        for k in ia:
            np.testing.assert_array_equal(ia[k], ib[k])


def test_two_envs_with_one_seed_give_identical_frames_and_infos(short):
    sc = short("quick/101", frames=41)
    _same(_roll(HandTrackingEnv(sc), 40, 7), _roll(HandTrackingEnv(sc), 40, 7))


def test_different_seeds_give_different_clips(short):
    sc = short(frames=5)
    a, b = _roll(HandTrackingEnv(sc), 3, 1), _roll(HandTrackingEnv(sc), 3, 2)
    assert not np.array_equal(a[-1][0], b[-1][0])


CHILD = """
import hashlib, numpy as np, gymnasium as gym
env = gym.make("handsim:handsim/HandTracking-v1", scenario="quick/011")
obs, info = env.reset(seed=5)
h = hashlib.sha256(obs.tobytes())
for _ in range(20):
    obs, *_ = env.step(np.array([320, 240], np.float32)); h.update(obs.tobytes())
print(h.hexdigest())
"""


@pytest.mark.slow
def test_frames_are_identical_in_another_process():
    env = gym.make("handsim:handsim/HandTracking-v1", scenario="quick/011")
    obs, _ = env.reset(seed=5)
    h = hashlib.sha256(obs.tobytes())
    for _ in range(20):
        obs, *_ = env.step(np.array([320, 240], np.float32))
        h.update(obs.tobytes())
    child = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                           check=True)
    assert child.stdout.strip() == h.hexdigest()


def test_async_vector_env_steps():
    envs = gym.make_vec("handsim:handsim/HandTracking-v1", num_envs=2,
                        vectorization_mode="async", scenario="quick/000")
    try:
        obs, info = envs.reset(seed=3)
        assert obs.shape == (2, 480, 640, 3)
        obs, reward, term, trunc, info = envs.step(np.full((2, 2), 100, np.float32))
        assert reward.shape == (2,)
    finally:
        envs.close()


@pytest.mark.parametrize("action", [[700, 10], [-1, 5], [10, 481], [np.nan, 3], [1, 2, 3]])
def test_action_outside_the_space_is_a_clear_error(short, action):
    env = HandTrackingEnv(short(frames=3))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be a point \(x, y\)"):
        env.step(np.array(action, np.float32))


def test_reward_is_one_on_the_hand_and_zero_off_it(short):
    env = HandTrackingEnv(short(frames=4))
    obs, info = env.reset(seed=0)
    _, r_on, _, _, info_on = env.step(info["hand_centroid"].astype(np.float32))
    _, r_off, _, _, info_off = env.step(np.array([639.0, 1.0], np.float32))
    assert (r_on, info_on["on_hand"]) == (1.0, True)
    assert (r_off, info_off["on_hand"]) == (0.0, False)


def test_terminated_at_the_last_frame(short):
    env = HandTrackingEnv(short(frames=3))
    env.reset(seed=0)
    assert env.step(np.array([1, 1], np.float32))[2] is False
    assert env.step(np.array([1, 1], np.float32))[2] is True
    with pytest.raises(ValueError, match="call reset"):
        env.step(np.array([1, 1], np.float32))


def test_no_array_is_shared_between_steps(short):
    env = HandTrackingEnv(short(frames=3))
    obs0, info0 = env.reset(seed=0)
    keep = obs0.copy()
    mask0, _ = env.unwrapped.ground_truth()
    obs1, *_ = env.step(np.array([1, 1], np.float32))
    assert np.array_equal(obs0, keep) and not np.shares_memory(obs0, obs1)
    mask1, _ = env.unwrapped.ground_truth()
    assert not np.shares_memory(mask0, mask1)
