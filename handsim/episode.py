"""Faithful copies of an env: what its episode is a function of, and the replay that rebuilds it.

A :class:`~handsim.env.HandTrackingEnv` episode is a function of the generator ``reset`` left,
the reset's factors and the number of steps taken (actions only score, they move nothing), so
``copy.deepcopy`` and ``pickle`` build a new env and replay those steps. The replay is checked
against the original's frame and generator, and a copy that could not be faithful (its
``np_random`` drawn from outside, camera frames fed in) is refused in one line.
"""

from __future__ import annotations

import copy
import hashlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from handsim.errors import HandsimError


@dataclass
class Episode:
    """What an episode's state is a function of, and the generator's state it left."""

    rng: np.random.Generator  # np_random as reset() left it, before the episode drew from it
    seed: int | None  # np_random_seed, as reset() left it
    factors: dict | None  # reset(options={"factors": ...})
    steps: int = 0
    rng_state: dict | None = None  # np_random's state after the last frame
    fed: bool = False  # a frame was drawn over a camera frame (feed())


def digest(frame: np.ndarray) -> str:
    """SHA-256 of a frame's bytes: the check that a replay reached the same frame."""
    return hashlib.sha256(frame.tobytes()).hexdigest()


def recipe(env) -> dict[str, Any]:
    """What rebuilds ``env`` as it is now; :class:`HandsimError` where a replay could not be
    faithful."""
    ep = env._episode
    if env._live is not None or (ep is not None and ep.fed):
        raise HandsimError("an env fed camera frames (feed()) cannot be copied or pickled: its "
                           "frames came from outside it; make a new env instead")
    if ep is not None and (env._np_random is None
                           or env._np_random.bit_generator.state != ep.rng_state):
        raise HandsimError("this env cannot be copied or pickled faithfully: its np_random was "
                           "drawn from or replaced outside it since reset(); draw from a "
                           "generator of your own")
    return {"cls": type(env), "args": env._constructor_args(),
            "spec": env.spec, "rng": env._np_random, "seed": env._np_random_seed,
            "episode": ep, "last_action": env._last_action,
            "digest": None if ep is None else digest(env._frame)}


def rebuild(made: dict[str, Any]):
    """A new env replaying the episode of ``made`` (from :func:`recipe`), checked."""
    env = made["cls"](*made["args"])
    env.spec = made["spec"]
    ep = made["episode"]
    if ep is None:
        env._np_random, env._np_random_seed = copy.deepcopy(made["rng"]), made["seed"]
        return env
    env._np_random, env._np_random_seed = copy.deepcopy(ep.rng), ep.seed
    env._begin(copy.deepcopy(ep.factors))
    for _ in range(ep.steps):
        env._advance()
    if digest(env._frame) != made["digest"] or env._episode.rng_state != ep.rng_state:
        raise HandsimError("this env's episode does not replay to the same frame, so it cannot "
                           "be copied faithfully; make a new env and reset it")
    env._last_action = copy.deepcopy(made["last_action"])
    return env
