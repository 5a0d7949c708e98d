"""The rendered clip the live tests track: 45 frames of quick/001's kind, with its truth."""

from __future__ import annotations

import pytest

from handsim.cli import main

SCENARIO = 'frames = 45\nseed = 2\nperson = "wei"\nsleeves = "short"\n'


@pytest.fixture(scope="package")
def rendered(tmp_path_factory):
    """A short simulator clip as mp4, lossless frames, truth CSV and masks."""
    d = tmp_path_factory.mktemp("clip")
    (d / "s.toml").write_text(SCENARIO)
    assert main(["render", str(d / "s.toml"), "--out", str(d / "a.mp4"), "--truth",
                 str(d / "a.csv"), "--frames", str(d / "frames"), "--masks",
                 str(d / "m.npz")]) == 0
    return d
