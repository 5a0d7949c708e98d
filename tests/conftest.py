"""Shared fixtures: short scenarios so the suite stays fast; interruptible subprocesses."""

from __future__ import annotations

import dataclasses
import signal
import subprocess

import pytest

from handsim.world.scenario import load_scenario


@pytest.fixture
def short():
    """A shipped scenario cut to ``frames`` frames."""

    def make(name: str = "quick/001", frames: int = 60, **changes):
        s = load_scenario(name)
        return dataclasses.replace(s, frames=frames, **changes)

    return make


def popen_interruptible(cmd: list[str], **kwargs) -> subprocess.Popen:
    """Start ``cmd`` so that SIGINT reaches it as Ctrl-C would.

    A test run started in the background by a non-interactive shell inherits SIGINT ignored,
    and so would its children. A process that has a handler installed passes SIG_DFL on to
    the programs it starts (handlers are not inherited across exec); the child's Python then
    raises KeyboardInterrupt on SIGINT.
    """
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return subprocess.Popen(cmd, **kwargs)
    finally:
        signal.signal(signal.SIGINT, previous)


@pytest.fixture
def interruptible():
    return popen_interruptible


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
