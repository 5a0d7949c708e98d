"""What several test files share: waiting on another process, starting one that Ctrl-C reaches,
its children in /proc, the synthetic plate, and the HTFOA split clip's layout.

Imported as ``helpers`` (tests/ is on sys.path, as for ``user_trackers``); the fixtures built on
these live in conftest.py.
"""

from __future__ import annotations

import json
import signal
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

#: [s] how often wait_for looks again: short beside the seconds a bench takes to start.
POLL_S = 0.05

#: [s] a generous bound on waiting for another process (a spawn pool starting on a loaded
#: 2-core machine takes seconds): it bounds a hung test, it is not what a test asserts.
PATIENCE_S = 120.0


def wait_for(condition: Callable[[], object], what: str, timeout: float = PATIENCE_S):
    """Poll ``condition()`` until it is true and return its value; AssertionError saying
    ``what`` was awaited after ``timeout`` s.

    Only for a condition in another process (a file it writes, its children), where there is
    no event to wait on: polling is the only way to see it.
    """
    deadline = time.monotonic() + timeout
    while not (value := condition()):
        if time.monotonic() > deadline:
            raise AssertionError(f"waited {timeout} s for {what}")
        time.sleep(POLL_S)
    return value


def saved_runs(out: Path) -> list[dict]:
    """The runs a bench has saved so far in ``out`` (none before its results.json exists)."""
    path = out / "results.json"
    return json.loads(path.read_text())["runs"] if path.exists() else []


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


def children(pid: int) -> list[int]:
    """The processes whose parent is ``pid``, from /proc."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie, ended but not reaped, does not)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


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


#: The HTFOA split clip of the synthetic hand (tests/tracker): a large, still, textured
#: skin-coloured patch (a face) as (x0, y0, x1, y1), and a start box (x, y, w, h) holding the
#: hand and a strip of the patch, a third of the features.
DISTRACTOR = (300, 110, 470, 340)
START_BOX = (205, 130, 165, 170)
