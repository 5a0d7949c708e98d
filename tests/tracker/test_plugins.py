"""Trackers from outside the package: the protocol, import paths, entry points, OpenCV's."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest

import tracker
from tracker.api import ProtocolError, TrackResult, as_result


def test_plain_returns_become_results():
    assert as_result((10, 20), "t", (4, 6)).box == (8.0, 17.0, 4, 6)
    r = as_result((10, 20, 30, 40), "t")
    assert r.centroid == (25.0, 40.0) and not r.lost
    assert as_result(None, "t").lost and as_result((np.nan, 1), "t").lost
    assert isinstance(as_result(r, "t"), TrackResult)
    with pytest.raises(ProtocolError, match="tracker t: update\\(\\) must return"):
        as_result("left", "t")


def test_an_import_path_makes_a_checked_tracker(synthetic):
    frame, mask = synthetic.frame(200, 240)
    t = tracker.make("user_trackers:HoldStill", margin=3)
    assert t.inner.margin == 3
    t.init(frame, synthetic.box(mask))
    r = t.update(frame)
    x, y, w, h = synthetic.box(mask)
    assert r.centroid == (x + w / 2, y + h / 2) and r.box[2:] == (w, h)
    with pytest.raises(ValueError, match="frame size changed"):  # the API's checks apply
        t.update(frame[:100])


@pytest.mark.parametrize("path, message", [
    ("nosuchmodule_xyz:T", "cannot import module 'nosuchmodule_xyz'"),
    ("user_trackers:Missing", "has no 'Missing'"),
    ("user_trackers:NoUpdate", "has no update\\(\\) method"),
    ("user_trackers:annotations", "is not a class or function"),
])
def test_bad_import_paths_are_one_line_errors(path, message):
    with pytest.raises(ProtocolError, match=message):
        tracker.make(path)


def test_unknown_parameters_of_a_user_tracker_name_it():
    with pytest.raises(ProtocolError, match="tracker user_trackers:HoldStill: cannot be made"):
        tracker.make("user_trackers:HoldStill", window=3)


def test_a_user_tracker_sees_read_only_frames(synthetic):
    frame, mask = synthetic.frame(200, 240)
    t = tracker.make("user_trackers:Scribbler")
    t.init(frame, synthetic.box(mask))
    with pytest.raises(ValueError, match="read-only"):
        t.update(frame)


def _fake_distribution(root, name, value):
    """An installed distribution as importlib.metadata finds it: a dist-info on sys.path."""
    info = root / "fakeplug-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: fakeplug\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(f"[handtrack.trackers]\n{name} = {value}\n")


def test_a_plugin_with_a_built_in_name_is_ignored_with_a_warning(tmp_path, monkeypatch):
    _fake_distribution(tmp_path, "htfoa", "user_trackers:HoldStill")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.warns(UserWarning, match="plugin 'htfoa'.*ignored"):
        names = tracker.names()
    assert names.count("htfoa") == 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert type(tracker.make("htfoa")).__name__ == "HTFOA"


PLUGIN = {
    "pyproject.toml": """
        [build-system]
        requires = ["setuptools"]
        build-backend = "setuptools.build_meta"

        [project]
        name = "handtrack-holdstill"
        version = "0.1"

        [project.entry-points."handtrack.trackers"]
        holdstill = "holdstill:HoldStill"
        """,
    "holdstill.py": """
        class HoldStill:
            def init(self, frame, box):
                x, y, w, h = box
                self.centre = (x + w / 2, y + h / 2)

            def update(self, frame):
                return self.centre
        """,
}


@pytest.mark.slow
def test_an_installed_plugin_is_found_by_name_and_benched(tmp_path):
    src, site = tmp_path / "src", tmp_path / "site"
    src.mkdir()
    for name, text in PLUGIN.items():
        (src / name).write_text(textwrap.dedent(text))
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                    "--no-build-isolation", "--target", str(site), str(src)], check=True,
                   capture_output=True)
    suite = tmp_path / "suite"
    suite.mkdir()
    (suite / "a.toml").write_text('frames = 30\nseed = 3\nperson = "wei"\n')
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}
    code = ("import tracker; print(tracker.names()); t = tracker.make('holdstill'); "
            "print(type(t.inner).__module__)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert "'holdstill'" in p.stdout and "holdstill" in p.stdout.splitlines()[-1], p.stderr
    p = subprocess.run([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                        "--trackers", "holdstill,camshift", "--jobs", "1", "--out",
                        str(tmp_path / "res")], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert "| holdstill |" in p.stdout


def test_opencv_mil_follows_a_hand_and_is_deterministic(synthetic):
    path = [(150 + 3 * k, 240) for k in range(30)]

    def run():
        t = tracker.make("opencv-mil")
        frame, mask = synthetic.frame(*path[0])
        t.init(frame, synthetic.box(mask))
        return [t.update(synthetic.frame(*p)[0]).centroid for p in path[1:]]

    a, b = run(), run()
    assert a == b
    assert abs(a[-1][0] - path[-1][0]) < 25


def test_contrib_trackers_say_how_to_get_them():
    from tracker import opencv

    for name in ("opencv-kcf", "opencv-csrt"):
        if name not in opencv.available():
            with pytest.raises(ValueError, match="opencv-contrib-python-headless"):
                tracker.make(name)
