"""``handtrack render``: files written, and user mistakes as one line with a non-zero exit."""

from __future__ import annotations

import csv
import subprocess
import sys

import cv2

from handsim.cli import main


def test_render_writes_video_truth_and_contact_sheet(tmp_path):
    scenario = tmp_path / "tiny.toml"
    scenario.write_text('frames = 24\nperson = "mei"\nsleeves = "short"\n')
    out, truth, sheet = tmp_path / "a.mp4", tmp_path / "a.csv", tmp_path / "s.png"
    assert main(["render", str(scenario), "--seed", "3", "--out", str(out), "--truth",
                 str(truth), "--preview", str(sheet)]) == 0
    cap = cv2.VideoCapture(str(out))
    n = 0
    while cap.read()[0]:
        n += 1
    assert n == 24
    with truth.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["frame", "cx", "cy", "x", "y", "w", "h", "visible"]
    assert len(rows) == 25 and rows[1][0] == "0" and float(rows[1][7]) > 0.9
    assert cv2.imread(str(sheet)).shape[1] == 4 * 320


def test_user_mistakes_are_one_line_and_exit_2(tmp_path):
    for args in (["render", "quick/999", "--out", "a.mp4", "--truth", "a.csv"],
                 ["render", "quick/001", "--out", str(tmp_path / "no" / "a.mp4"), "--truth",
                  "a.csv"]):
        p = subprocess.run([sys.executable, "-m", "handsim.cli", *args], capture_output=True,
                           text=True, cwd=tmp_path)
        assert p.returncode == 2
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("handtrack: error:")
        assert "Traceback" not in p.stderr
