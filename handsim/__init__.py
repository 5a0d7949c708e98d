"""handsim: a Gymnasium hand-tracking simulator with exact ground truth.

``import handsim`` registers ``handsim/HandTracking-v0``; ``gymnasium.make(
"handsim:handsim/HandTracking-v0", scenario="quick/001")`` works in any process.
"""

from __future__ import annotations

ENV_ID = "handsim/HandTracking-v0"


def _register_envs() -> None:
    """Register the environment once (Gymnasium 1.x has no entry-point discovery)."""
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="handsim.env:HandTrackingEnv")


_register_envs()

__all__ = ["ENV_ID"]
