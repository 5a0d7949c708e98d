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


#: The synthetic plate: quick/001's room and user without the arm and hand.
PLATE_SCENARIO = ('frames = {frames}\nseed = 2\nperson = "wei"\nsleeves = "short"\n'
                  '[scene]\nhand = false\n')


def write_plate(folder, frames: int = 40, size: tuple[int, int] | None = None, video=True):
    """A synthetic plate (``[scene] hand = false``) of ``frames`` frames in ``folder``: an
    .mp4 video, or (``video=False``) a folder of PNG frames resized to ``size`` (w, h)."""
    import tomllib

    import cv2
    import numpy as np

    from handsim.env import HandTrackingEnv
    from handsim.world.scenario import parse_scenario

    sc = parse_scenario(tomllib.loads(PLATE_SCENARIO.format(frames=frames)), "plate", "plate")
    env = HandTrackingEnv(sc)
    obs, _ = env.reset(seed=sc.seed)
    shots = [obs]
    for _ in range(frames - 1):
        obs, *_ = env.step(np.array([0, 0], np.float32))
        shots.append(obs)
    folder.mkdir(parents=True, exist_ok=True)
    if video:
        path = folder / "plate.mp4"
        writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 30, (640, 480))
        for f in shots:
            writer.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
        writer.release()
        return path, shots
    path = folder / "frames"
    path.mkdir()
    for k, f in enumerate(shots):
        img = f if size is None else cv2.resize(f, size, interpolation=cv2.INTER_AREA)
        cv2.imwrite(str(path / f"{k:06d}.png"), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    return path, shots


@pytest.fixture(scope="session")
def plate_video(tmp_path_factory):
    """(path, RGB frames) of a 40-frame synthetic plate video, made once per test run."""
    return write_plate(tmp_path_factory.mktemp("plate"))
