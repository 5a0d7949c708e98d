"""The plate commands: render, bench and track --augment over a plate, record-plate, mistakes."""

from __future__ import annotations

import csv
import json

import cv2
import helpers
import pytest

from handsim.cli import main
from handsim.eval.live.augment import HEADER

#: quick/101 (the hand crossing the face, quickly) cut to a second and a half.
CROSSING = ('frames = 45\nseed = 6\nperson = "wei"\nsleeves = "short"\n'
            '[motion]\nkind = "across_face"\nspeed = "quick"\n')


def _crossing(tmp_path):
    path = tmp_path / "crossing.toml"
    path.write_text(CROSSING)
    return path


def _lines(path):
    with path.open() as fh:
        return list(csv.reader(fh))


def test_render_over_a_plate_writes_the_clip_and_its_truth(plate_video, tmp_path, capsys):
    out, truth = tmp_path / "a.mp4", tmp_path / "a.csv"
    assert main(["render", str(_crossing(tmp_path)), "--plate", str(plate_video[0]),
                 "--plate-frames", "0:19", "--out", str(out), "--truth", str(truth), "--seed",
                 "1"]) == 0
    rows = _lines(truth)
    assert len(rows) == 46 and sum(float(r[7]) > 0 for r in rows[1:]) > 30
    assert "crossing" in capsys.readouterr().out


def test_bench_over_a_plate_is_its_own_run(plate_video, tiny_suite, tmp_path, capsys):
    suite = tiny_suite("a", 10)
    out = tmp_path / "res"
    assert main(["bench", "--suite", str(suite), "--trackers", "camshift", "--plate",
                 str(plate_video[0]), "--out", str(out), "--jobs", "1"]) == 0
    res = json.loads((out / "results.json").read_text())
    assert res["suite"].endswith("over plate.mp4") and len(res["runs"]) == 1
    plain = tmp_path / "plain"
    assert main(["bench", "--suite", str(suite), "--trackers", "camshift", "--out",
                 str(plain), "--jobs", "1"]) == 0
    assert json.loads((plain / "results.json").read_text())["run"] != res["run"]


def test_track_augment_scores_the_tracker_against_exact_truth(plate_video, tmp_path, capsys):
    out, video = tmp_path / "aug.csv", tmp_path / "aug.mp4"
    scenario = tmp_path / "s.toml"
    scenario.write_text('frames = 25\nseed = 1\nperson = "mei"\n[motion]\nspeed = "quick"\n')
    assert main(["track", "--source", str(plate_video[0]), "--augment", str(scenario),
                 "--tracker", "msepf", "--out", str(out), "--video", str(video)]) == 0
    said = capsys.readouterr().out.strip().splitlines()[-1]
    assert said.startswith("s over") and "msepf tracked" in said and "on the hand in" in said
    rows = _lines(out)
    assert tuple(rows[0]) == HEADER and len(rows) == 1 + 10  # 40 frames: 30 calibrate
    assert all(r[12] and float(r[12]) > 0 for r in rows[1:])
    assert rows[1][13] == "1"  # started on the true box
    assert cv2.VideoCapture(str(video)).read()[0]


def test_record_plate_writes_frames_and_checks_them(plate_video, tmp_path, capsys):
    out = tmp_path / "me"
    assert main(["record-plate", "--source", str(plate_video[0]), "--seconds", "0.5",
                 "--out", str(out)]) == 0
    assert len(list(out.glob("*.png"))) == 15
    assert "one face, no moving hand" in capsys.readouterr().out


def test_record_plate_warns_of_a_moving_hand(tmp_path, capsys):
    clip = tmp_path / "hand.mp4"
    assert main(["render", str(_crossing(tmp_path)), "--out", str(clip), "--truth",
                 str(tmp_path / "t.csv")]) == 0
    capsys.readouterr()
    assert main(["record-plate", "--source", str(clip), "--seconds", "1.5", "--out",
                 str(tmp_path / "me")]) == 0
    assert "hand-sized skin blob moves" in capsys.readouterr().err


@pytest.mark.parametrize("argv, says", [
    (["render", "quick/001", "--plate", "nowhere.mp4", "--out", "a.mp4", "--truth", "a.csv"],
     "--plate nowhere.mp4 does not exist"),
    (["render", "quick/001", "--plate-frames", "0:5", "--out", "a.mp4", "--truth", "a.csv"],
     "--plate-frames needs --plate"),
    (["render", "quick/001", "--plate", "PLATE", "--plate-frames", "5:2", "--out", "a.mp4",
      "--truth", "a.csv"], "FIRST <= LAST"),
    (["render", "quick/001", "--plate", "PLATE", "--plate-frames", "0:500", "--out", "a.mp4",
      "--truth", "a.csv"], "runs past its end"),
    (["render", "quick/001", "--plate", "WALL", "--out", "a.mp4", "--truth", "a.csv"],
     "no face found"),
    (["render", "quick/001", "--plate", "PLATE", "--out", "PLATE", "--truth", "a.csv"],
     "would overwrite the input"),
    (["render", "quick/001", "--plate", "TEXT", "--out", "a.mp4", "--truth", "a.csv"],
     "not a video OpenCV can read"),  # and FFmpeg's own complaint is not printed
    (["track", "--source", "PLATE", "--augment", "quick/999", "--out", "t.csv"],
     "unknown scenario"),
    (["record-plate", "--source", "nowhere.mp4", "--out", "me"], "does not exist"),
    (["record-plate", "--source", "PLATE", "--seconds", "0", "--out", "me"], "seconds"),
])
def test_plate_mistakes_are_one_line_and_exit_2(plate_video, tmp_path, monkeypatch, capfd, argv,
                                               says):
    import numpy as np

    wall = tmp_path / "wall"
    wall.mkdir()
    for k in range(3):
        cv2.imwrite(str(wall / f"{k}.png"), np.full((480, 640, 3), 128, np.uint8))
    text = tmp_path / "notes.mp4"
    text.write_text("not a video")
    sub = {"PLATE": str(plate_video[0]), "WALL": str(wall), "TEXT": str(text)}
    before = plate_video[0].read_bytes()
    monkeypatch.chdir(tmp_path)
    try:
        code = main([sub.get(a, a) for a in argv])
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    err = capfd.readouterr().err  # the file descriptor: what FFmpeg itself prints counts too
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and says in lines[0], err
    assert plate_video[0].read_bytes() == before
    assert not (tmp_path / "a.mp4").exists()


def test_a_plate_folder_of_another_size_renders(tmp_path):
    folder, _ = helpers.write_plate(tmp_path, frames=8, size=(320, 240), video=False)
    assert main(["render", str(_crossing(tmp_path)), "--plate", str(folder), "--out",
                 str(tmp_path / "a.mp4"), "--truth", str(tmp_path / "a.csv")]) == 0


def test_render_over_a_plate_draws_both_hands_and_writes_both_hands_truth(plate_video,
                                                                          tmp_path):
    from handsim.eval.formats.masks import load_masks

    scenario = tmp_path / "two.toml"
    scenario.write_text(CROSSING + '[scene]\nother_hand = "still"\n')
    out, truth, masks = tmp_path / "b.mp4", tmp_path / "b.truth.csv", tmp_path / "b.npz"
    assert main(["render", str(scenario), "--plate", str(plate_video[0]), "--plate-frames",
                 "0:19", "--out", str(out), "--truth", str(truth), "--masks", str(masks)]) == 0
    rows = _lines(tmp_path / "b.hands.csv")
    assert rows[0][:4] == ["frame", "hand", "detected", "score"] and len(rows) == 1 + 2 * 45
    assert [r[1] for r in rows[1:3]] == ["A", "B"]
    assert sum(r[2] == "1" for r in rows[2::2]) > 40  # the other hand, in view over the plate
    m = load_masks(masks)
    assert m.other is not None and m.other.bits.any()
    assert not (m.bits & m.other.bits).any()  # a pixel shows one hand at most
