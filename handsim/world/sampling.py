"""Scenarios drawn at random: every factor from its documented range, for training and for
robustness tests that should not overfit the shipped suites.

What is drawn, besides the factors (:data:`handsim.world.factors.FACTORS`, their ``sample``
ranges): the person (one of ``scenarios/people.toml``, their skin tone then set by the
``skin_tone`` factor), the path kind (across, around or free), whether the posture changes, the
scenario's own seed, whether a second person is behind the user (walking at the
``bystander_speed_mps`` factor), and whether the user's other hand is in the clip (with the
``other_hand_*`` factors). The clip has RANDOM_FRAMES frames unless ``frames`` is fixed.

The other hand's draws come from a stream of their own, seeded by the scenario's seed, so a
random scenario's other factors are the same whether it has the other hand or not.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from handsim.errors import ScenarioError
from handsim.world import factors as fx
from handsim.world.scenario import MAX_SEED, MOTIONS, Scenario, load_people, parse_scenario

RANDOM_FRAMES = 300  # [frames] 10 s at 30 fps, a quick-suite clip
CHOICES = ("person", "kind", "posture_change", "second_person", "other_hand", "frames")
#: The share of random scenarios with a second person behind the user. Real footage shows one
#: less often (one real clip in nine, people moving behind a close-up wave; none of 40 real
#: photos of people gesturing at home and at work), but it defeats every flock there, so
#: robustness runs see it at three times that rate.
SECOND_PERSON_SHARE = 0.3
#: The share of random scenarios with the user's other hand in the clip: the distractor most
#: like the target (same skin, size and motion), where every tracker fails on real two-hand
#: clips, so robustness runs see it in half of them.
OTHER_HAND_SHARE = 0.5
#: The other hand's stream is seeded by (the scenario's seed, this number): any fixed number
#: names a stream apart from the scenario's own.
OTHER_HAND_STREAM = 28


def sample_scenario(rng: np.random.Generator, **fixed: Any) -> Scenario:
    """A scenario drawn from ``rng``; ``fixed`` sets any factor (``speed_mps=1.5``) or choice
    (``person``, ``kind``, ``posture_change``, ``second_person``, ``other_hand`` (bool),
    ``frames``). The same draws,
    the same scenario."""
    unknown = sorted(set(fixed) - set(fx.FACTORS) - set(CHOICES))
    if unknown:
        raise ScenarioError(f"sample_scenario: unknown factor {unknown[0]!r}; give one of "
                            f"{', '.join([*fx.FACTORS, *CHOICES])}")
    people = sorted(load_people())
    draws = {"person": people[int(rng.integers(len(people)))],
             "kind": MOTIONS[int(rng.integers(len(MOTIONS)))],
             "posture_change": bool(rng.random() < 0.5),
             "seed": int(rng.integers(0, MAX_SEED))}
    values = fx.sample_factors(rng, {k: v for k, v in fixed.items() if k in fx.FACTORS})
    draws["second_person"] = bool(rng.random() < SECOND_PERSON_SHARE)  # after the factors
    values.update(_other_hand(draws["seed"], fixed))
    choice = {**draws, **{k: v for k, v in fixed.items() if k in CHOICES}}
    data = {"frames": choice.get("frames", RANDOM_FRAMES), "seed": draws["seed"],
            "person": choice["person"],
            "motion": {"kind": choice["kind"], "posture_change": choice["posture_change"]},
            "scene": {"second_person": bool(choice["second_person"])},
            "factors": values}
    name = f"random/{fx.digest(data)}"
    return parse_scenario(data, "sample_scenario", name)


def _other_hand(seed: int, fixed: dict[str, Any]) -> dict[str, float]:
    """The other hand's factors from their own stream, or none (no other hand)."""
    rng = np.random.default_rng((seed, OTHER_HAND_STREAM))
    present = bool(rng.random() < OTHER_HAND_SHARE)
    given = {k: v for k, v in fixed.items() if k in fx.OTHER_HAND_FACTORS}
    values = fx.sample_factors(rng, given, names=fx.OTHER_HAND_FACTORS)
    if "other_hand" in fixed:
        if not isinstance(fixed["other_hand"], bool):
            raise ScenarioError(f"sample_scenario: other_hand must be True or False, got "
                                f"{fixed['other_hand']!r}")
        present = fixed["other_hand"]
        if present and given.get("other_hand_in_view", 1.0) == 0:
            raise ScenarioError("sample_scenario: other_hand=True with other_hand_in_view=0 "
                                "(never in view) contradict each other")
    elif "other_hand_in_view" in given:
        present = values["other_hand_in_view"] > 0
    if not present:
        if "other_hand_gap_hw" in given:
            raise ScenarioError("sample_scenario: other_hand_gap_hw needs the other hand "
                                "(other_hand=True, or other_hand_in_view above 0)")
        return {}
    return values
