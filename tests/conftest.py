"""Shared fixtures: short scenarios so the suite stays fast."""

from __future__ import annotations

import dataclasses

import pytest

from handsim.scenario import load_scenario


@pytest.fixture
def short():
    """A shipped scenario cut to ``frames`` frames."""

    def make(name: str = "quick/001", frames: int = 60, **changes):
        s = load_scenario(name)
        return dataclasses.replace(s, frames=frames, **changes)

    return make
