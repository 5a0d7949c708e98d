"""handtrack fidelity: the same statistics on simulated and real clips, and the gap."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from handsim.cli import main
from handsim.eval import fidelity as fd


def test_blur_grows_with_the_smear_along_the_motion_only():
    rng = np.random.default_rng(0)
    noise = cv2.GaussianBlur(rng.normal(0, 40, (200, 200)).astype(np.float32), (0, 0), 1.0)
    tex = np.clip(128 + noise, 0, 255).astype(np.uint8)
    along = [fd.blur_length(cv2.blur(tex, (n, 1))[20:-20, 20:-20], np.array([1.0, 0.0]))
             for n in (1, 5, 9, 15)]
    assert along[0] < 0.2 and np.all(np.diff(along) > 1)
    assert fd.blur_length(cv2.blur(tex, (9, 1))[20:-20, 20:-20], np.array([0.0, 1.0])) < 0.1


def test_chromaticity_of_a_skin_patch():
    r, g, spread = fd.chroma(np.full((10, 10, 3), (200, 150, 100), np.uint8))
    assert (round(r, 3), round(g, 3)) == (0.444, 0.333) and spread == pytest.approx(0)


def test_the_gap_of_a_clip_against_itself_is_inside(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 40\nseed = 3\nperson = "wei"\n[motion]\nspeed = "quick"\n')
    real = tmp_path / "real"
    real.mkdir()
    assert main(["render", str(scenario), "--out", str(real / "clip.mp4"), "--truth",
                 str(tmp_path / "mask.csv"), "--keypoints", str(tmp_path / "kp.csv")]) == 0
    capsys.readouterr()
    # A real clip's truth is its landmarks' bounds: write the rendered clip's so.
    rows = np.loadtxt(tmp_path / "kp.csv", delimiter=",", skiprows=1).reshape(-1, 64)
    seen = np.loadtxt(tmp_path / "mask.csv", delimiter=",", skiprows=1)[:, -1]
    xy = rows[:, 1:].reshape(-1, 21, 3)[..., :2]
    lo, hi = xy.min(axis=1), xy.max(axis=1)
    lines = ["frame,cx,cy,x,y,w,h,visible"] + [
        f"{k},{(a[0] + b[0]) / 2},{(a[1] + b[1]) / 2},{a[0]},{a[1]},{b[0] - a[0]},{b[1] - a[1]},"
        f"{int(v)}" for k, (a, b, v) in enumerate(zip(lo, hi, seen, strict=True))]
    (real / "clip.truth.csv").write_text("\n".join(lines) + "\n")
    assert main(["fidelity", "--suite", str(scenario), "--real", str(real), "--json",
                 "--out", str(tmp_path / "f")]) == 0
    stats = json.loads(capsys.readouterr().out)["stats"]
    for name in ("speed_hw", "speed_hw_p95"):  # the same truth: the same motion
        assert stats[name]["inside"] and stats[name]["ratio"] == pytest.approx(1.0, abs=0.02)
    for name in ("hand_r", "hand_g", "face_r", "face_g"):  # mp4's colour against lossless frames
        assert stats[name]["ratio"] == pytest.approx(1.0, abs=0.03), (name, stats[name])
    assert all(set(v) == {"sim", "real", "ratio", "inside"} for v in stats.values())
    assert (tmp_path / "f" / "fidelity.png").stat().st_size > 10_000


@pytest.mark.parametrize("real, message", [("nope", "is not a folder"),
                                           ("empty", "holds no clip with its truth")])
def test_a_bad_real_folder_is_one_line(tmp_path, capsys, real, message):
    (tmp_path / "empty").mkdir()
    assert main(["fidelity", "--real", str(tmp_path / real)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
