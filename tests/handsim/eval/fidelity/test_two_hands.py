"""Two hands together: distance, crossings and the other hand's motion, alike on real
landmark files and on a simulated clip's env info."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from handsim.cli import main
from handsim.errors import HandsimError
from handsim.eval.fidelity import sources as fc
from handsim.eval.fidelity import two_hands as th

SHARED = Path(__file__).resolve().parents[4].parent / "shared" / "reference" / "real_clips"
#: A hand 40 px wide (index MCP to little MCP) and 60 px tall, its centroid at (0, 0).
TEMPLATE = np.zeros((21, 2))
TEMPLATE[5], TEMPLATE[17], TEMPLATE[0], TEMPLATE[12] = (-20, 0), (20, 0), (0, 30), (0, -30)


def _hands(centres) -> np.ndarray:
    """(N, 21, 2) a template hand at each (x, y) centre; NaN where the centre is None."""
    return np.stack([np.full((21, 2), np.nan) if c is None else TEMPLATE + c for c in centres])


def _crossing(n: int = 15):
    """Target A sweeps right 10 px a frame from x = 200 while B at x = 300 drifts 1 px a frame
    down: their 40 px wide boxes overlap for |dx| < 40, from frame 7 to 13."""
    a = _hands([(200 + 10 * k, 200) for k in range(n)])
    b = _hands([(300, 200 + k) for k in range(n)])
    return a, b


def _write_hands(path: Path, a: np.ndarray, b: np.ndarray) -> None:
    head = "frame,hand,detected,score," + ",".join(f"x{i},y{i}" for i in range(21))
    lines = [head]
    for k in range(len(a)):
        for name, h in (("A", a[k]), ("B", b[k])):
            if np.isfinite(h).all():
                lines.append(f"{k},{name},1,1.0," + ",".join(f"{v:g}" for v in h.ravel()))
            else:
                lines.append(f"{k},{name},0," + "," * 42)
    path.write_text("\n".join(lines) + "\n")


def _write_truth(path: Path, hand: np.ndarray) -> None:
    lo, hi = hand.min(axis=1), hand.max(axis=1)
    lines = ["frame,cx,cy,x,y,w,h,visible"] + [
        f"{k},{(p[0] + q[0]) / 2},{(p[1] + q[1]) / 2},{p[0]},{p[1]},{q[0] - p[0]},{q[1] - p[1]},1"
        for k, (p, q) in enumerate(zip(lo, hi, strict=True))]
    path.write_text("\n".join(lines) + "\n")


def _write_video(path: Path, frames: int, fps: float) -> None:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (640, 480))
    rng = np.random.default_rng(2)
    for _ in range(frames):
        writer.write(rng.integers(60, 200, (480, 640, 3), dtype=np.uint8))
    writer.release()


def test_hands_held_apart_are_their_centre_distance_in_hand_widths():
    a = _hands([(100, 200)] * 20)
    b = _hands([(300, 200)] * 19 + [None])  # the last frame: B not found
    s = th.clip_samples(a, b, 30.0)
    assert th.hand_width_px(a, b) == pytest.approx(40.0)
    assert s["hands_distance_hw"] == pytest.approx([5.0] * 19)  # 200 px / 40 px
    assert s["crossings"] == [0.0] and s["two_hand_s"] == pytest.approx([19 / 30])
    assert s["crossing_speed_hw"] == [] and s["other_speed_hw"] == []  # nobody moves
    stats = th.summarise(s)
    assert stats["hands_distance_hw"] == stats["hands_distance_hw_p10"] == pytest.approx(5.0)
    assert stats["crossings_per_s"] == 0.0 and "crossing_speed_hw" not in stats


def test_a_crossing_is_counted_once_with_its_rate_and_speed():
    a, b = _crossing()
    assert th.crossing_onsets(a, b) == [7]
    s = th.clip_samples(a, b, 30.0)
    stats = th.summarise(s)
    assert stats["crossings_per_s"] == pytest.approx(1 / (15 / 30))  # one in half a second
    assert s["crossing_speed_hw"] == pytest.approx([np.hypot(10, 1) / 40])
    # A moves 0.25 hand widths a frame (> MOVING_HW) in every step; B 1 px = 0.025
    assert s["other_speed_hw"] == pytest.approx([0.025] * 14)
    assert stats["hands_distance_hw_p10"] < stats["hands_distance_hw"]


def test_an_overlap_resumed_after_a_short_loss_is_not_a_new_crossing():
    over, apart, lost = (320, 200), (400, 200), None
    b = _hands([(300, 200)] * 12)
    held = _hands([apart, over, lost, lost, over, over, apart, apart, apart, apart, over, over])
    assert th.crossing_onsets(held, b) == [1, 10]
    # the hands met while one was lost for a moment: the overlap after is a crossing...
    short = _hands([apart, lost, lost, lost, over] + [over] * 7)
    assert th.crossing_onsets(short, b) == [4]
    # ...but not after a loss longer than MAX_GAP, when the overlap may be old
    long = _hands([apart] + [lost] * th.MAX_GAP + [over] * (11 - th.MAX_GAP))
    assert th.crossing_onsets(long, b) == []


def test_a_landmark_file_is_read_with_its_target_from_the_truth_and_its_rate_from_the_video(
        tmp_path):
    a, b = _crossing()
    _write_hands(tmp_path / "clip.hands.csv", a, b)
    target, other, fps = th.read_hands(tmp_path / "clip.hands.csv")
    assert fps == th.DEFAULT_FPS and np.allclose(target, a) and np.allclose(other, b)
    _write_truth(tmp_path / "clip.truth.csv", b)  # this clip's target is B
    _write_video(tmp_path / "clip.mp4", 15, 10.0)
    target, other, fps = th.read_hands(tmp_path / "clip.hands.csv")
    assert fps == pytest.approx(10.0) and np.allclose(target, b) and np.allclose(other, a)
    s = th.summarise(th.clip_samples(target, other, fps))
    assert s["crossings_per_s"] == pytest.approx(1 / 1.5)  # 15 frames at 10 fps
    assert "other_speed_hw" not in s  # the target B moves 0.025 hand widths a frame: held


def test_a_file_without_hand_identities_is_one_line(tmp_path):
    path = tmp_path / "bad.hands.csv"
    _write_hands(path, *_crossing())
    path.write_text(path.read_text().replace(",B,", ",C,"))
    with pytest.raises(HandsimError, match="hand column must name A or B"):
        th.read_hands(path)


def _infos(a: np.ndarray, b: np.ndarray | None, hidden: dict[int, int] | None = None):
    """Env info of the hands ``a`` and ``b`` (None: no other hand; NaN frames: out of view),
    with ``hidden`` {frame: how many of B's keypoints are hidden}."""
    for k in range(len(a)):
        info = {"hand_keypoints": a[k], "hand_keypoints_visible": np.ones(21, bool)}
        if b is not None:
            seen = np.full(21, np.isfinite(b[k]).all())
            seen[:(hidden or {}).get(k, 0)] = False
            info["other_hand_keypoints"] = np.nan_to_num(b[k], nan=-50.0)  # drawn off frame
            info["other_hand_keypoints_visible"] = seen
        yield info


def test_the_simulated_clip_s_info_reads_as_its_hands_csv_would():
    a, b = _crossing()
    b[3] = np.nan
    hands = th.InfoHands(30.0)
    for info in _infos(a, b, hidden={5: 10, 9: 11}):  # B mostly hidden at 9: not found
        hands.add(info)
    b[9] = np.nan
    assert hands.samples() == th.clip_samples(a, b, 30.0)
    alone = th.InfoHands(30.0)  # a scenario without the other hand: no sample at all
    for info in _infos(a, None):
        alone.add(info)
    assert alone.samples() == {}


def test_the_real_range_spans_the_clips_and_the_simulated_value_is_judged_in_it():
    a, b = _crossing()
    crossing = th.clip_samples(a, b, 30.0)
    apart = th.clip_samples(_hands([(100, 200)] * 20), _hands([(300, 200)] * 20), 30.0)
    out = th.compare(apart, [crossing, apart])
    assert out["hands_distance_hw"]["by_clip"][1] == 5.0
    assert out["hands_distance_hw"]["high"] == 5.0 and out["hands_distance_hw"]["inside"]
    assert out["crossings_per_s"]["low"] == 0.0 and out["crossings_per_s"]["high"] == 2.0
    assert out["crossing_speed_hw"]["by_clip"][1] is None  # no crossing there
    assert out["crossing_speed_hw"]["sim"] is None and out["crossing_speed_hw"]["inside"] is None
    assert not th.compare(th.clip_samples(a, a + (0, 40), 30.0), [apart])[
        "hands_distance_hw"]["inside"]  # 1 hand width apart: closer than any real clip
    none = th.compare({}, [crossing])  # no simulated clip shows both hands
    assert all(v["sim"] is None and v["inside"] is None for v in none.values())


def test_fidelity_shows_the_two_hand_statistics_of_real_files_and_the_simulated_info(
        tmp_path, capsys, monkeypatch):
    a, b = _crossing(30)
    real = tmp_path / "real"
    real.mkdir()
    _write_video(real / "clip.mp4", 30, 30.0)
    _write_truth(real / "clip.truth.csv", a)
    _write_hands(real / "clip.hands.csv", a, b)
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 30\nseed = 3\nperson = "wei"\n')

    def fake_sim_stream(sc, on_info=None):  # the suite's env info: these same two hands
        frame = np.full((480, 640, 3), 100, np.uint8)
        for info in _infos(a, b):
            on_info(info)
            yield frame, None, None

    monkeypatch.setattr(fc, "sim_stream", fake_sim_stream)
    assert main(["fidelity", "--suite", str(scenario), "--real", str(real), "--json",
                 "--out", str(tmp_path / "f")]) == 0
    two = json.loads(capsys.readouterr().out)["two_hands"]
    assert set(two) == set(th.STATS) and all(v["inside"] for v in two.values())
    saved = json.loads((tmp_path / "f" / "fidelity.json").read_text())
    assert saved["two_hands"] == two and saved["two_hands_real"][0].endswith("clip.hands.csv")
    assert main(["fidelity", "--suite", str(scenario), "--real", str(real)]) == 0
    text = capsys.readouterr().out
    assert "| crossings_per_s | per second | 1 | 1 | 1 - 1 | yes | 1 | 30 / 30 |" in text
    assert "5 of 5 two-hand statistics inside the real range" in text


@pytest.mark.skipif(not (SHARED / "two_hands").is_dir(), reason="the shared clips are absent")
def test_the_shared_two_hand_clips_read_as_plausible_signing():
    files = th.real_files(SHARED / "two_hands")
    assert len(files) == 3
    for f in files:
        stats = th.summarise(th.clip_samples(*th.read_hands(f)))
        assert all(np.isfinite(v) for v in stats.values())
        assert 1.0 < stats["hands_distance_hw"] < 8.0  # hands of one signer before her chest
        assert 0.0 <= stats["hands_distance_hw_p10"] <= stats["hands_distance_hw"]
        assert 0.0 <= stats["crossings_per_s"] < 5.0
        assert 0.0 <= stats["other_speed_hw"] < 1.0
