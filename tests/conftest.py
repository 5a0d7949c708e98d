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
