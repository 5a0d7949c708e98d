"""Shared fixtures: short scenarios so the suite stays fast, interruptible subprocesses, a
synthetic plate (built on tests/helpers.py)."""

from __future__ import annotations

import dataclasses

import helpers
import pytest

from handsim.world.scenario import load_scenario


@pytest.fixture
def short():
    """A shipped scenario cut to ``frames`` frames."""

    def make(name: str = "quick/001", frames: int = 60, **changes):
        s = load_scenario(name)
        return dataclasses.replace(s, frames=frames, **changes)

    return make


@pytest.fixture
def interruptible():
    return helpers.popen_interruptible


#: Short scenarios for bench tests: one slow, one quick, one with posture changes.
TINY_SCENARIOS = {
    "a": 'frames = 30\nseed = 3\nperson = "wei"\nsleeves = "short"\n',
    "b": 'frames = 30\nseed = 4\nperson = "mei"\n[motion]\nspeed = "quick"\n',
    "c": 'frames = 30\nseed = 5\nperson = "lin"\n[motion]\nposture_change = true\n',
}


@pytest.fixture
def tiny_suite(tmp_path):
    """A folder suite of the TINY_SCENARIOS named (default a and b), ``frames`` long."""

    def make(names: str = "ab", frames: int = 30):
        folder = tmp_path / f"suite_{names}_{frames}"
        folder.mkdir()
        for name in names:
            text = TINY_SCENARIOS[name].replace("frames = 30", f"frames = {frames}")
            (folder / f"{name}.toml").write_text(text)
        return folder

    return make


@pytest.fixture(scope="session")
def plate_video(tmp_path_factory):
    """(path, RGB frames) of a 40-frame synthetic plate video, made once per test run."""
    return helpers.write_plate(tmp_path_factory.mktemp("plate"))
