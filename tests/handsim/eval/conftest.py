"""An environment whose info tells of the user's other hand crossing the target: the bench's
crossing counts tested on today's one-hand scenes."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture
def crossing_env(monkeypatch):
    """Make every :class:`handsim.env.HandTrackingEnv` report ``other_hand_bbox``: a box the
    target's size beside it (apart), over the target's box at the frames ``over`` (a range),
    zeros (not seen) at the frames ``hidden``."""
    from handsim import env as env_module

    def install(over: range, hidden: frozenset = frozenset()):
        class CrossingEnv(env_module.HandTrackingEnv):
            def reset(self, **kwargs):
                self._crossing_frame = 0
                obs, info = super().reset(**kwargs)
                return obs, self._with_other(info)

            def step(self, action):
                self._crossing_frame += 1
                *out, info = super().step(action)
                return (*out, self._with_other(info))

            def _with_other(self, info):
                k = self._crossing_frame
                x, y, w, h = (int(v) for v in info["hand_bbox"])
                box = (0, 0, 0, 0) if k in hidden else (x, y, w, h) if k in over else \
                    (x + w + 50, y, w, h)
                return {**info, "other_hand_bbox": np.array(box, np.int64)}

        monkeypatch.setattr(env_module, "HandTrackingEnv", CrossingEnv)

    return install
