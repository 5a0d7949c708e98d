"""Copies of an env mid-episode: ``copy.deepcopy`` and ``pickle`` (here and in another process,
of the env and of ``gymnasium.make``'s wrappers) go on with the same frames, info, truth and
rendering, bit for bit; a copy that could not be faithful is refused in one line."""

from __future__ import annotations

import copy
import pickle
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from handsim.env import HandTrackingEnv
from handsim.errors import HandsimError

#: Where the copy is made, and how many steps both go on for.
AT, MORE = 40, 20
NORMALISATION_ADVICE = ".*symmetric and normalized space.*"  # as in test_env.py


def _action(info) -> np.ndarray:
    """The true centroid (a hit), or a corner when there is none (a miss): rewards vary."""
    c = info["hand_centroid"]
    return np.nan_to_num(c, nan=1.0).astype(np.float32)


def _go_on(env, info, steps: int) -> list:
    """(observation, reward, terminated, info, mask, labels, rendering) of ``steps`` steps."""
    out = []
    for _ in range(steps):
        obs, reward, term, trunc, info = env.step(_action(info))
        mask, labels = env.unwrapped.ground_truth()
        out.append((obs, reward, term, trunc, info, mask, labels, env.render()))
    return out


def _same(a: list, b: list) -> None:
    assert len(a) == len(b)
    for ra, rb in zip(a, b, strict=True):
        for x, y in zip(ra, rb, strict=True):
            if isinstance(x, dict):
                assert x.keys() == y.keys()
                for k in x:
                    np.testing.assert_array_equal(x[k], y[k], err_msg=k)
            else:
                np.testing.assert_array_equal(x, y)


def _at(env, seed: int = 7, **reset):
    obs, info = env.reset(seed=seed, **reset)
    for _ in range(AT):
        obs, _, _, _, info = env.step(_action(info))
    return info


@pytest.fixture
def env_at(short):
    env = HandTrackingEnv(short("quick/001", frames=AT + MORE + 1), render_mode="rgb_array")
    return env, _at(env)


@pytest.mark.parametrize("how", ["deepcopy", "pickle"])
def test_a_copy_mid_episode_goes_on_with_the_same_frames_and_truth(how, env_at):
    env, info = env_at
    twin = copy.deepcopy(env) if how == "deepcopy" else pickle.loads(pickle.dumps(env))
    assert twin is not env
    mine = _go_on(env, info, MORE)
    _same(_go_on(twin, info, MORE), mine)
    assert mine[-1][2] is True  # both reached the episode's end


CHILD = """
import pickle, sys
sys.path.insert(0, sys.argv[3])
from test_env_copy import MORE, _go_on
env, info = pickle.load(open(sys.argv[1], "rb"))
pickle.dump(_go_on(env, info, MORE), open(sys.argv[2], "wb"))
"""


@pytest.mark.slow
def test_a_pickled_env_goes_on_identically_in_another_process(env_at, tmp_path):
    env, info = env_at
    (tmp_path / "env.pkl").write_bytes(pickle.dumps((env, info)))
    subprocess.run([sys.executable, "-c", CHILD, str(tmp_path / "env.pkl"),
                    str(tmp_path / "out.pkl"), str(__import__("pathlib").Path(__file__).parent)],
                   check=True, timeout=300, capture_output=True)
    _same(pickle.loads((tmp_path / "out.pkl").read_bytes()), _go_on(env, info, MORE))


def test_copying_gymnasium_make_wrappers_copies_the_env_faithfully():
    env = gym.make("handsim/HandTracking-v1", scenario="quick/001", render_mode="rgb_array")
    info = _at(env, seed=4)
    twin, thawed = copy.deepcopy(env), pickle.loads(pickle.dumps(env))
    assert twin.unwrapped is not env.unwrapped and thawed.unwrapped is not env.unwrapped
    assert twin.spec == env.spec
    mine = _go_on(env, info, 5)
    _same(_go_on(twin, info, 5), mine)
    _same(_go_on(thawed, info, 5), mine)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=NORMALISATION_ADVICE)
        check_env(copy.deepcopy(env).unwrapped)


def test_a_copy_of_a_random_env_keeps_its_drawn_scenario_and_factors():
    env = HandTrackingEnv("random")
    info = _at(env, seed=11, options={"factors": {"speed_mps": 1.5}})
    twin = copy.deepcopy(env)
    assert twin.scenario == env.scenario
    _same(_go_on(twin, info, 3), _go_on(env, info, 3))


def test_a_copy_after_np_random_was_drawn_from_outside_is_refused(env_at):
    env, _ = env_at
    env.np_random.random()  # the frames from here on are no function of the episode alone
    for make in (copy.deepcopy, pickle.dumps):
        with pytest.raises(HandsimError, match="np_random was drawn from or replaced") as exc:
            make(env)
        assert "\n" not in str(exc.value)


def test_an_env_over_a_plate_copies_until_fed_a_camera_frame(plate_video):
    import dataclasses

    from handsim.world.scenario import load_scenario

    s = load_scenario("quick/101")
    sc = dataclasses.replace(s, frames=30, scene=dataclasses.replace(
        s.scene, plate=str(plate_video[0])))
    env = HandTrackingEnv(sc)
    obs, info = env.reset(seed=2)
    info = _go_on(env, info, 10)[-1][4]
    twin = pickle.loads(pickle.dumps(env))
    _same(_go_on(twin, info, 5), _go_on(env, info, 5))
    env.feed(plate_video[1][0], np.array([250, 120, 140, 170]))
    env.step(np.array([320, 240], np.float32))  # a frame drawn over the camera's
    with pytest.raises(HandsimError, match=r"fed camera frames \(feed\(\)\) cannot be copied"):
        copy.deepcopy(env)
