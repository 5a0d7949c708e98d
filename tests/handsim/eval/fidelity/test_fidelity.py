"""handtrack fidelity: the same statistics on simulated and real clips, and the gap."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from handsim.cli import main
from handsim.eval.fidelity import meter as fd
from handsim.eval.fidelity import summary as fr


def _moving_patch(face_box, frames=16, step=12):
    """A textured 60 px square moving ``step`` px a frame over a plain wall, with a face box."""
    rng = np.random.default_rng(1)
    tex = cv2.GaussianBlur(rng.normal(128, 60, (60, 60)), (0, 0), 1.0).clip(0, 255)
    for k in range(frames):
        frame = np.full((480, 640, 3), 90, np.uint8)
        x = 40 + step * k
        frame[200:260, x:x + 60] = tex.astype(np.uint8)[..., None]
        yield frame, np.array([x, 200, 60, 60], float), face_box


@pytest.mark.parametrize("face, name", [((500, 20, 80, 80), "survival_5_fast"),
                                        ((150, 180, 120, 120), "survival_5_fast_face")])
def test_feature_survival_is_told_apart_by_the_face(face, name):
    samples = fd.measure(_moving_patch(np.array(face, float)))
    other = name + "_face" if not name.endswith("_face") else name[:-5]
    assert samples[name] and other not in samples  # 12 px a frame on a 60 px hand: "fast"
    assert np.median(samples[name]) > 0.8  # the patch's features follow it over a plain wall


def test_a_hand_box_at_the_face():
    assert fd.at_face([100, 100, 50, 50], [120, 120, 100, 100])
    assert not fd.at_face([100, 100, 50, 50], [148, 148, 100, 100])  # 4 of 2500 px² over it
    assert not fd.at_face([100, 100, 50, 50], None)


@pytest.mark.slow  # render, measure and plot: the command end to end
def test_the_gap_of_a_clip_against_itself_is_inside(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 20\nseed = 3\nperson = "wei"\n[motion]\nspeed = "quick"\n')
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


def test_what_no_real_clip_shows_is_listed_not_compared():
    sim = {"survival_5_fast": [0.9, 0.8], "survival_5_fast_face": [0.2, 0.3]}
    real = [{"survival_5_fast": [0.6]}, {"speed_hw": [0.1]}]
    sides = fd.one_sided(sim, real)
    assert sides == {"sim": {"survival_5_fast_face": 0.25}, "real": {"speed_hw": 0.1,
                                                                     "speed_hw_p95": 0.1}}
    assert set(fd.compare(sim, real)) == {"survival_5_fast"}
    text = fr.table(fd.compare(sim, real), sides)
    assert "(sim only, not compared): survival_5_fast_face 0.25" in text
    assert "| survival_5_fast | 0.85 | 0.6 |" in text and text.split("\n")[2].endswith("| 2 / 1 |")
    assert "(real only, not compared): speed_hw 0.1" in text


def test_texture_reads_flat_walls_and_grainy_ones():
    rng = np.random.default_rng(2)
    wall = np.full((480, 640, 3), 150, np.uint8)
    grain = np.clip(150 + rng.normal(0, 8, (480, 640, 1)), 0, 255).astype(np.uint8).repeat(3, 2)
    flat = fd.measure([(wall, None, None)] * 2)
    rough = fd.measure([(grain, None, None)] * 2)
    assert flat["texture_flat"] == [1.0, 1.0] and rough["texture_flat"][0] < 0.1
    assert rough["texture_block_std"][0] > 6 > flat["texture_block_std"][0]


def test_light_change_reads_a_flickering_room_and_ignores_the_hand():
    rng = np.random.default_rng(3)
    room = np.clip(120 + rng.normal(0, 10, (480, 640, 1)), 0, 255).repeat(3, 2)
    hand = np.array([200, 150, 100, 120], float)

    def clip(gains, hand_level):
        for k, g in enumerate(gains):
            frame = np.clip(room * g, 0, 255).astype(np.uint8)
            frame[150:270, 200:300] = hand_level[k]  # the hand changes; the room must not
            yield frame, hand, None

    still = fd.measure(clip([1.0] * 4, [60, 200, 90, 250]))["light_change"]
    beat = fd.measure(clip([1.0, 1.02, 1.0, 1.02], [100] * 4))["light_change"]
    assert still == [0.0, 0.0, 0.0] and np.allclose(beat, 2.0, atol=0.05)


def test_each_real_clip_s_own_value_is_kept_to_see_which_sets_the_range():
    sim = {"hand_r": [0.42, 0.43]}
    real = [{"hand_r": [0.40, 0.40, 0.40]}, {"speed_hw": [0.1]}, {"hand_r": [0.44, 0.44]}]
    stat = fd.compare(sim, real)["hand_r"]
    assert stat["by_clip"] == [0.4, None, 0.44]
    assert stat["low"] == 0.4 and stat["high"] == 0.44 and stat["inside"]


def test_corners_around_the_hand_tell_a_plain_wall_from_a_busy_room():
    rng = np.random.default_rng(5)
    busy = cv2.GaussianBlur(rng.normal(128, 50, (480, 640)), (0, 0), 1.2).clip(0, 255)
    hand = np.array([280, 200, 80, 80], float)
    plain = np.full((480, 640), 90.0)
    frames = []
    for room in (plain, busy):
        f = room.copy()
        f[200:280, 280:360] = busy[:80, :80]  # the same textured hand before each
        frames.append(np.repeat(f.astype(np.uint8)[..., None], 3, 2))
    on_plain = fd.measure([(frames[0], hand, None)])["corners_around_hand"][0]
    on_busy = fd.measure([(frames[1], hand, None)])["corners_around_hand"][0]
    assert on_plain < 0.05 and 0.6 < on_busy < 1.6
