"""Edges of ``handtrack score`` and of the command's own output: a tracker that prints, masks of
another clip, a criterion without masks, a full disk under stdout, numbers in messages."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tracker
from handsim.cli import main

SCENARIO = 'frames = {frames}\nseed = {seed}\nperson = "wei"\nsleeves = "short"\n'


class Printer:
    """A user's tracker that prints as it goes, from Python and straight to file descriptor 1."""

    def init(self, frame, box):
        print("starting on", box)
        x, y, w, h = box
        self.centre = (x + w / 2, y + h / 2)

    def update(self, frame):
        print("a frame")
        os.write(1, b"from C, as it were\n")
        return self.centre


class RefusesFrames:
    """A user's tracker whose ``init`` refuses the clip's frames with a ValueError."""

    def init(self, frame, box):
        raise ValueError("needs a grey frame")

    def update(self, frame):
        return None


def _render(d: Path, name: str, frames: int, seed: int) -> Path:
    (d / f"{name}.toml").write_text(SCENARIO.format(frames=frames, seed=seed))
    assert main(["render", str(d / f"{name}.toml"), "--out", str(d / f"{name}.mp4"),
                 "--truth", str(d / f"{name}.csv"), "--masks", str(d / f"{name}.npz")]) == 0
    return d


@pytest.fixture(scope="module")
def clips(tmp_path_factory) -> Path:
    """c (12 frames), longer (20 frames, another seed) and twin (12 frames, another seed),
    each as NAME.mp4, NAME.csv and NAME.npz (its masks)."""
    d = tmp_path_factory.mktemp("clips")
    _render(d, "c", 12, 3)
    _render(d, "longer", 20, 5)
    return _render(d, "twin", 12, 8)


def _score(clips: Path, *extra: str) -> list[str]:
    return ["score", "--video", str(clips / "c.mp4"), "--truth", str(clips / "c.csv"), *extra]


def test_a_tracker_that_prints_leaves_score_json_one_line(clips, capfd):
    assert main(_score(clips, "--tracker", f"{__name__}:Printer", "--json")) == 0
    out, err = capfd.readouterr()
    assert len(out.splitlines()) == 1, out
    assert json.loads(out)["tracker"] == f"{__name__}:Printer"
    assert "a frame" in err and "from C, as it were" in err


def test_a_tracker_refusing_the_clip_is_named_in_scores_one_line(clips, capsys):
    assert main(_score(clips, "--tracker", f"{__name__}:RefusesFrames")) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert f"tracker {__name__}:RefusesFrames: ValueError: needs a grey frame" in err[0]


def test_a_tracker_without_numba_says_what_to_install_in_one_line(clips, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba raises ImportError
    assert main(_score(clips, "--tracker", "msepf")) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'numba>=0.60'" in err[0]


@pytest.mark.parametrize("other, says", [
    ("longer", r"holds 20 masks but --truth .*c\.csv has 12 frames"),
    ("twin", r"twin\.npz do not belong to the clip of --truth .*c\.csv: frame 0"),
])
def test_masks_of_another_clip_are_refused_naming_both(other, says, clips, capsys):
    assert main(_score(clips, "--masks", str(clips / f"{other}.npz"))) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and __import__("re").search(says, err), err


def test_a_criterion_is_taken_with_the_clips_own_masks_and_refused_without(clips, capsys):
    assert main(_score(clips, "--masks", str(clips / "c.npz"), "--criterion", "mask",
                       "--json")) == 0
    assert json.loads(capsys.readouterr().out)["criterion"] == "mask"
    assert main(_score(clips, "--criterion", "mask")) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--criterion mask needs --masks" in err, err


@pytest.mark.slow
def test_stdout_on_a_full_disk_is_one_line():
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "handsim.cli", "list"], stdout=full,
                              stderr=subprocess.PIPE, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == ("handtrack: error: cannot write stdout: no space left on "
                                   "device; free some space or write elsewhere")


@pytest.mark.parametrize("value, shown", [(np.float64(3.5), "got 3.5"),
                                          (np.int64(10**9), "got 1000000000"),
                                          (np.float32(np.nan), "got nan")])
def test_parameter_errors_print_numbers_as_numbers(value, shown):
    with pytest.raises(ValueError) as exc:
        tracker.make("htfoa", n_nby=value)
    assert str(exc.value).endswith(shown) and "np." not in str(exc.value), exc.value


def test_an_action_error_prints_numbers_as_numbers(short):
    from handsim.env import HandTrackingEnv

    env = HandTrackingEnv(short(frames=3))
    env.reset(seed=0)
    with pytest.raises(ValueError) as exc:
        env.step(np.array([700, 10], np.float32))
    assert str(exc.value).endswith("got [700.0, 10.0]"), exc.value
