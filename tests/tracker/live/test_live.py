"""``handtrack track`` and ``handtrack score``: files, the view server, Ctrl-C, bad input."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import urllib.request
from pathlib import Path

import cv2
import numpy as np
import pytest
from helpers import wait_for as until

from handsim.cli import main
from tracker.live.loop import HEADER, track
from tracker.live.status import LOST, ON_HAND, WAITING, FrameRate, frame_status
from tracker.live.view import ViewServer


def _rows(path: Path) -> list[list[str]]:
    with path.open() as fh:
        return list(csv.reader(fh))


def _first_box(truth: Path) -> str:
    row = _rows(truth)[1]
    return ",".join(row[3:7])


def test_tracking_a_rendered_video_file_writes_a_row_per_frame(rendered, tmp_path, capsys):
    out = tmp_path / "traj.csv"
    # HTFOA: its output is the flock's mean, which this row-by-row check compares with the
    # true centroid (the guided flock's median sits toward the wrist, see tracker.guided).
    assert main(["track", "--source", str(rendered / "a.mp4"), "--tracker", "htfoa", "--init",
                 _first_box(rendered / "a.csv"), "--out", str(out), "--video",
                 str(tmp_path / "ann.mp4")]) == 0
    printed = capsys.readouterr().out
    assert "video" in printed and "640x480" in printed and "45 frames" in printed
    rows = _rows(out)
    assert tuple(rows[0]) == HEADER and len(rows) == 46
    truth = _rows(rendered / "a.csv")
    for row, t in zip(rows[1:11], truth[1:11], strict=True):
        assert row[8] == "0" and int(row[9]) == 50
        assert abs(float(row[2]) - float(t[1])) < 25 and abs(float(row[3]) - float(t[2])) < 25
    cap = cv2.VideoCapture(str(tmp_path / "ann.mp4"))
    assert cap.read()[0]


def test_auto_start_waits_for_a_still_hand_in_the_box(tmp_path):
    """A skin-coloured textured patch appears in the start box at frame 10 and stays."""
    frames = tmp_path / "frames"
    frames.mkdir()
    rng = np.random.default_rng(0)
    tex = np.clip(np.array([200, 140, 110]) + rng.normal(0, 18, (200, 160, 3)), 0, 255)
    for k in range(40):
        img = np.full((480, 640, 3), (60, 90, 140), np.uint8)
        if k >= 10:
            img[100:300, 80:240] = tex.astype(np.uint8)
        cv2.imwrite(str(frames / f"{k:04d}.png"), img[..., ::-1])
    summary = track(str(frames), tmp_path / "t.csv", "fof", "auto", announce=lambda s: None)
    rows = _rows(tmp_path / "t.csv")[1:]
    started = next(i for i, r in enumerate(rows) if r[2])
    assert 10 + 14 <= started <= 10 + 16  # half a second of a filled, still box at 30 fps
    assert all(r[8] == "1" and r[2] == "" for r in rows[:started])
    assert summary.frames == 40 and summary.tracked == 40 - started


def test_the_view_server_answers_with_a_jpeg_frame_and_the_status():
    server = ViewServer(port=0)
    try:
        server.update(tracker="fof", source="video a.mp4: 64x48 at 30 fps")
        for k in range(3):
            server.publish(np.full((48, 64, 3), 128, np.uint8), frames=k + 1, state=ON_HAND)
        with urllib.request.urlopen(server.url + "/frame.jpg", timeout=5) as r:
            body = r.read()
            assert r.headers["Content-Type"] == "image/jpeg" and body[:2] == b"\xff\xd8"
        with urllib.request.urlopen(server.url + "/", timeout=5) as r:
            page = r.read()
            assert b'<img src="/stream"' in page and b'fetch("/status.json"' in page
            assert b"http" not in page  # every resource from this server: none from outside
        with urllib.request.urlopen(server.url + "/status.json", timeout=5) as r:
            assert r.headers["Content-Type"] == "application/json"
            got = json.loads(r.read())
        assert got["tracker"] == "fof" and got["frames"] == 3 and got["state"] == ON_HAND
        assert got["source"].startswith("video a.mp4") and got["fps"] > 0
        with urllib.request.urlopen(server.url + "/stream", timeout=5) as r:
            assert r.headers["Content-Type"].startswith("multipart/x-mixed-replace")
            assert b"Content-Type: image/jpeg" in r.read(200)
    finally:
        server.close()


def test_the_frame_rate_is_measured_over_the_last_second():
    rate = FrameRate()
    for k in range(31):  # 30 intervals of 1/30 s
        rate.tick(100.0 + k / 30)
    assert rate.fps(now=101.0) == pytest.approx(30.0, rel=0.05)
    assert rate.fps(now=103.0) == 0.0  # the frames stopped coming


def test_the_status_says_on_the_hand_lost_or_waiting():
    from tracker.api import TrackResult

    def result(lost, c=(10.0, 20.0)):
        return TrackResult(centroid=np.array(c), box=(0, 0, 5, 5), points=np.zeros((0, 2)),
                           groups=np.zeros(0, int), lost=lost)

    assert frame_status(1, None, waiting=True)["state"] == WAITING
    on = frame_status(5, result(False))
    assert on == {"frames": 5, "state": ON_HAND, "lost": False, "has_position": True,
                  "on_true_hand": None}
    assert frame_status(5, result(True))["state"] == LOST
    assert frame_status(5, result(False, (np.nan, np.nan)))["state"] == LOST
    assert frame_status(5, result(False), on_true_hand=False)["state"] == "off the hand"
    assert frame_status(5, result(False), on_true_hand=True)["state"] == ON_HAND


@pytest.mark.slow
def test_sigint_leaves_a_complete_csv(rendered, tmp_path, interruptible):
    frames = tmp_path / "long"
    frames.mkdir()
    src = sorted((rendered / "frames").glob("*.png"))
    for k in range(400):  # a long source: the clip looped
        (frames / f"{k:05d}.png").symlink_to(src[k % len(src)])
    out = tmp_path / "t.csv"
    proc = interruptible([sys.executable, "-m", "handsim.cli", "track", "--source", str(frames),
                          "--init", _first_box(rendered / "a.csv"), "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    until(lambda: out.exists() and len(_rows(out)) >= 21, "20 rows written")
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr  # as bench and sweep after Ctrl-C
    assert "interrupted" in stdout and "Traceback" not in stderr
    rows = _rows(out)
    assert 20 <= len(rows) - 1 < 400
    assert all(len(r) == len(HEADER) for r in rows)
    assert [int(r[0]) for r in rows[1:]] == list(range(len(rows) - 1))


def test_scoring_a_rendered_clip_matches_the_bench(rendered):
    from handsim.eval.scoring.clip_score import score_clip
    from handsim.eval.scoring.sequence import run_sequence

    bench = {r["tracker"]: r for r in run_sequence(str(rendered / "s.toml"), ["htfoa", "fof"])}
    for name in ("htfoa", "fof"):
        run = score_clip(str(rendered / "frames"), rendered / "a.csv", name, rendered / "m.npz")
        for key in ("start", "tracked_frames", "lost_at", "on_hand_fraction", "precision_20px"):
            assert run[key] == bench[name][key], key


def test_score_reads_otb_ground_truth(rendered, tmp_path, capsys):
    otb = tmp_path / "groundtruth_rect.txt"
    rows = _rows(rendered / "a.csv")[1:]
    otb.write_text("\n".join("\t".join(r[3:7]) for r in rows) + "\n")
    assert main(["score", "--video", str(rendered / "a.mp4"), "--truth", str(otb),
                 "--tracker", "fof", "--json"]) == 0
    run = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert run["frames"] == 45 and run["tracked_frames"] >= 1


def _cli(args, cwd):
    return subprocess.run([sys.executable, "-m", "handsim.cli", *args], capture_output=True,
                          text=True, cwd=cwd)


@pytest.mark.slow
def test_bad_inputs_are_one_line_errors_and_write_nothing(rendered, tmp_path):
    corrupt = tmp_path / "corrupt.mp4"
    corrupt.write_bytes(b"\x00not a video" * 100)
    empty = tmp_path / "empty"
    empty.mkdir()
    short = tmp_path / "short.csv"
    short.write_text("\n".join((rendered / "a.csv").read_text().splitlines()[:10]) + "\n")
    bad = tmp_path / "bad.txt"
    bad.write_text("1,2,3,4\n5,6,seven,8\n")
    cases = [
        (["track", "--source", "9", "--out", "o.csv"], "no camera at 9"),
        (["track", "--source", str(corrupt), "--out", "o.csv"], "cannot read video"),
        (["track", "--source", str(tmp_path / "nope.mp4"), "--out", "o.csv"], "does not exist"),
        (["track", "--source", str(empty), "--out", "o.csv"], "holds no images"),
        (["track", "--source", str(rendered / "a.mp4"), "--init", "600,400,100,100", "--out",
          "o.csv"], "box must lie inside the 640x480 frame"),
        (["track", "--source", str(rendered / "a.mp4"), "--init", "1,2", "--out", "o.csv"],
         "--init must be 'auto' or x,y,w,h"),
        (["score", "--video", str(rendered / "a.mp4"), "--truth", str(short)],
         "has 9 rows, fewer than the frames"),
        (["score", "--video", str(rendered / "a.mp4"), "--truth", str(bad)],
         "bad.txt line 2: 'seven' is not a number"),
    ]
    for args, message in cases:
        p = _cli(args, tmp_path)
        assert p.returncode == 2, (args, p.stderr)
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and message in lines[0], (message, p.stderr)
        assert "Traceback" not in p.stderr
        assert not (tmp_path / "o.csv").exists()
