"""handsim: a Gymnasium hand-tracking simulator with exact ground truth.

``import handsim`` registers ``handsim/HandTracking-v1``; ``gymnasium.make(
"handsim:handsim/HandTracking-v1", scenario="quick/001")`` works in any process.

Layers, each importing only those before it: ``world`` (what is simulated), ``render`` (how it
looks, and the truth drawn with it), the entry points ``env`` and ``cli``, and ``eval`` (scoring,
bench, reports, file formats), which ``cli`` uses. ``errors`` is shared by all.
"""

from __future__ import annotations

ENV_ID = "handsim/HandTracking-v1"
RANDOM_ENV_ID = "handsim/HandTrackingRandom-v1"  # a fresh scenario drawn at every reset


def _register_envs() -> None:
    """Register the environments once (Gymnasium 1.x has no entry-point discovery)."""
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="handsim.env:HandTrackingEnv")
    if RANDOM_ENV_ID not in gymnasium.registry:
        gymnasium.register(id=RANDOM_ENV_ID, entry_point="handsim.env:HandTrackingEnv",
                           kwargs={"scenario": "random"})


_register_envs()


def __getattr__(name: str):
    # ``handsim.HandTrackingEnv`` and ``handsim.sample_scenario`` without importing the
    # renderer at ``import handsim``.
    if name == "HandTrackingEnv":
        from handsim.env import HandTrackingEnv

        return HandTrackingEnv
    if name == "sample_scenario":
        from handsim.world.sampling import sample_scenario

        return sample_scenario
    raise AttributeError(f"module 'handsim' has no attribute {name!r}")


__all__ = ["ENV_ID", "RANDOM_ENV_ID", "HandTrackingEnv", "sample_scenario"]
