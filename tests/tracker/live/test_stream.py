"""``handtrack track --source http://...``: a network camera tracked live, its drops survived,
its absence said in one line; and the live page, in headless Chromium, showing the run."""

from __future__ import annotations

import csv
import signal
import socket
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from helpers import wait_for as until
from live_view import BROWSER, browse, filled_page, free_port, status
from mjpeg_server import MjpegServer, Play, jpegs

from tracker.live.loop import HEADER, track
from tracker.live.status import LOST, OFF_HAND, ON_HAND, WAITING
from tracker.live.stream import Reconnect, is_url, redact
from tracker.live.view import ViewServer

CLIP = 45
#: Columns of a trajectory row that do not depend on when it was tracked (all but t_ms).
STEADY = [i for i, name in enumerate(HEADER) if name != "t_ms"]


def _rows(path: Path) -> list[list[str]]:
    with path.open() as fh:
        return list(csv.reader(fh))


@pytest.fixture(scope="module")
def clip(rendered):
    """The rendered clip's frames as a camera's JPEGs, and the tracker's first box."""
    frames = [cv2.imread(str(p))[..., ::-1] for p in sorted((rendered / "frames").glob("*.png"))]
    box = ",".join(_rows(rendered / "a.csv")[1][3:7])
    return jpegs(frames), box, _rows(rendered / "a.csv")[1:]


def _track(url: str, out: Path, box: str, *extra: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "handsim.cli", "track", "--source", url,
                           "--tracker", "htfoa", "--init", box, "--out", str(out), *extra],
                          capture_output=True, text=True, cwd=cwd, timeout=300)


def _near_truth(rows, truth, frames) -> bool:
    return all(rows[k][8] == "0" and abs(float(rows[k][2]) - float(truth[k][1])) < 25
               and abs(float(rows[k][3]) - float(truth[k][2])) < 25 for k in frames)


@pytest.mark.slow
def test_a_network_camera_is_tracked_live(clip, tmp_path):
    frames, box, truth = clip
    camera = MjpegServer(frames, [Play(0, CLIP)])
    try:
        run = _track(camera.url, tmp_path / "t.csv", box, "--reconnect", "0", cwd=tmp_path)
    finally:
        camera.close()
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""
    lines = run.stdout.splitlines()
    assert lines[0] == f"stream {camera.url}: 640x480 at 30 fps (assumed: the stream sends none)"
    assert lines[-1].startswith(f"{CLIP} frames (stream ended), {CLIP} tracked")
    rows = _rows(tmp_path / "t.csv")
    assert tuple(rows[0]) == HEADER and len(rows) == CLIP + 1
    assert _near_truth(rows[1:], truth, range(CLIP))  # htfoa holds this clip throughout


@pytest.mark.slow
def test_a_dropped_stream_is_reconnected_and_the_run_goes_on(clip, tmp_path):
    """The camera closes the connection after frame 14, goes quiet after frame 29 (the read
    times out), and is down after frame 44: the run reconnects twice, keeps the tracker's
    state, gives up after its two attempts and ends with its summary and whole outputs."""
    frames, box, truth = clip
    steady = MjpegServer(frames, [Play(0, CLIP)])
    try:  # the same frames without a drop, for reference
        track(steady.url, tmp_path / "ref.csv", "htfoa", tuple(map(float, box.split(","))),
              reconnect=Reconnect(attempts=0), announce=lambda line: None)
    finally:
        steady.close()
    camera = MjpegServer(frames, [Play(0, 15), Play(15, 30, "stall"), Play(30, CLIP)])
    try:
        run = _track(camera.url, tmp_path / "t.csv", box, "--reconnect", "2", "--video",
                     str(tmp_path / "t.mp4"), cwd=tmp_path)
    finally:
        camera.close()
    assert run.returncode == 0, run.stderr
    assert "Traceback" not in run.stderr
    said = [line.removeprefix(f"stream {camera.url} ") for line in run.stdout.splitlines()]
    assert said[1:] == [
        "dropped after 15 frames: reconnect attempt 1 of 2 in 0.5 s",
        "back after 1 attempt(s)",
        "dropped after 30 frames: reconnect attempt 1 of 2 in 0.5 s",
        "back after 1 attempt(s)",
        "dropped after 45 frames: reconnect attempt 1 of 2 in 0.5 s",
        "dropped after 45 frames: reconnect attempt 2 of 2 in 1 s",
        f"{CLIP} frames (stream lost, 2 reconnect attempts failed), {CLIP} tracked, "
        + said[-1].split(" tracked, ")[1]]
    assert camera.connections == 5  # three plays, then two attempts answered 503
    rows, ref = _rows(tmp_path / "t.csv"), _rows(tmp_path / "ref.csv")
    assert [[r[i] for i in STEADY] for r in rows] == [[r[i] for i in STEADY] for r in ref]
    assert _near_truth(rows[1:], truth, range(15, 25))  # on the hand after the reconnect
    video = cv2.VideoCapture(str(tmp_path / "t.mp4"))
    assert int(video.get(cv2.CAP_PROP_FRAME_COUNT)) == CLIP
    assert not list(tmp_path.glob(".*partial*"))


def test_reconnecting_waits_longer_each_time_and_hides_passwords():
    assert [Reconnect().delay(i) for i in range(6)] == [0.5, 1, 2, 4, 8, 8]
    assert is_url("rtsp://cam/live") and is_url("HTTP://cam/video.mjpg")
    assert not is_url("clip.mp4") and not is_url("0") and not is_url("http:/cam")
    assert redact("rtsp://admin:pa:ss@10.0.0.9:554/live") == "rtsp://admin:***@10.0.0.9:554/live"
    assert redact("http://10.0.0.9/video.mjpg") == "http://10.0.0.9/video.mjpg"


def test_the_view_notes_the_reconnect_and_the_summary_says_why_the_run_ended(tmp_path):
    rng = np.random.default_rng(0)
    patch = np.clip(np.array([200, 140, 110]) + rng.normal(0, 25, (100, 90, 3)), 0, 255)
    frames = []
    for k in range(10):  # a textured skin-coloured patch moving right 4 px a frame
        img = np.full((480, 640, 3), (60, 90, 140), np.uint8)
        img[190:290, 150 + 4 * k:240 + 4 * k] = patch.astype(np.uint8)
        frames.append(img)
    camera = MjpegServer(jpegs(frames), [Play(0, 5), Play(5, 10)])
    view = ViewServer(port=0)
    said = []
    try:
        summary = track(camera.url, tmp_path / "t.csv", "fof", (150, 190, 90, 100), view=view,
                        reconnect=Reconnect(attempts=1, first_s=0.0), announce=said.append)
        shown = view.status()
    finally:
        view.close()
        camera.close()
    assert summary.frames == 10 and summary.ended == "stream lost, 1 reconnect attempt failed"
    assert said[2] == f"stream {camera.url} back after 1 attempt(s)"
    assert shown["note"] == said[-1] == (f"stream {camera.url} dropped after 10 frames: "
                                         "reconnect attempt 1 of 1 in 0 s")
    assert shown["frames"] == 10 and shown["tracker"] == "fof"
    assert shown["state"] == ON_HAND and shown["source"].startswith("stream http://127.0.0.1")
    rows = _rows(tmp_path / "t.csv")[1:]
    assert [float(r[2]) for r in rows] == sorted(float(r[2]) for r in rows)  # follows it right


def _silent_listener() -> socket.socket:
    """A port that accepts connections and never answers."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen(4)
    return s


@pytest.mark.slow
def test_a_url_nobody_serves_is_one_line_and_exit_2(tmp_path):
    silent = _silent_listener()
    try:
        port = silent.getsockname()[1]
        cases = [
            (["track", "--source", f"http://127.0.0.1:{free_port()}/video.mjpg", "--out",
              "o.csv"], "cannot open stream http://127.0.0.1:"),
            (["track", "--source", f"http://127.0.0.1:{port}/video.mjpg", "--out", "o.csv"],
             f"cannot open stream http://127.0.0.1:{port}/video.mjpg: no MJPEG or RTSP video "
             "from it within 5 s"),
            (["track", "--source", f"rtsp://admin:secret@127.0.0.1:{port}/live", "--out",
              "o.csv", "--view", "--port", str(free_port())],
             f"cannot open stream rtsp://admin:***@127.0.0.1:{port}/live"),
            (["record-plate", "--source", f"rtsp://127.0.0.1:{port}/live", "--out", "plate"],
             "cannot open stream rtsp://"),
        ]
        for args, message in cases:
            # the subprocess timeout is the bound: an open that hung would fail here
            p = subprocess.run([sys.executable, "-m", "handsim.cli", *args],
                               capture_output=True, text=True, cwd=tmp_path, timeout=120)
            assert p.returncode == 2, (args, p.stderr)
            lines = p.stderr.strip().splitlines()
            assert len(lines) == 1 and message in lines[0], (message, p.stderr)
            assert "secret" not in p.stderr + p.stdout
            assert not (tmp_path / "o.csv").exists() and not (tmp_path / "plate").exists()
    finally:
        silent.close()


@pytest.mark.slow
def test_record_plate_records_a_network_camera(clip, tmp_path):
    frames, _, _ = clip
    camera = MjpegServer(frames, [Play(0, CLIP)])
    try:
        p = subprocess.run([sys.executable, "-m", "handsim.cli", "record-plate", "--source",
                            camera.url, "--seconds", "1", "--out", "plate"],
                           capture_output=True, text=True, cwd=tmp_path, timeout=300)
    finally:
        camera.close()
    assert p.returncode == 0, p.stderr
    assert "wrote 30 frames (1.0 s) to plate" in p.stdout  # at the assumed 30 fps
    assert len(list((tmp_path / "plate").glob("*.png"))) == 30


@pytest.mark.slow
@pytest.mark.skipif(BROWSER is None, reason="no Chromium to load the page in")
def test_the_live_page_shows_the_run_in_a_browser(clip, tmp_path, interruptible):
    frames, box, _ = clip
    camera = MjpegServer(frames + frames[-2:0:-1], [Play(0, 100_000)], fps=30)  # back and forth
    port = free_port()
    run = interruptible([sys.executable, "-m", "handsim.cli", "track", "--source", camera.url,
                         "--tracker", "htfoa", "--init", box, "--out", str(tmp_path / "t.csv"),
                         "--view", "--port", str(port)],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    view = f"http://127.0.0.1:{port}"
    try:
        assert run.stdout.readline() == f"live view: {view}\n"
        seen = until(lambda: (s := status(view)) and s["frames"] >= 30 and s, "30 frames in")
        assert seen["tracker"] == "htfoa" and seen["source"].startswith(f"stream {camera.url}")
        dom = filled_page(view + "/", "tracker", "htfoa")  # the script polled the status
        cell = {k: dom.split(f'id="{k}"')[1].split(">", 1)[1].split("<", 1)[0]
                for k in ("state", "fps", "frames", "source")}
        assert cell["state"] in (ON_HAND, LOST, OFF_HAND, WAITING)
        assert float(cell["fps"]) > 0 and int(cell["frames"]) >= seen["frames"]
        assert cell["source"].startswith(f"stream {camera.url}: 640x480")
        assert '<tr id="truth" hidden' in dom  # no truth on a plain run
        shot = tmp_path / "page.png"
        browse(view + "/", screenshot=shot)
        assert cv2.imread(str(shot)) is not None
        run.send_signal(signal.SIGINT)
        stdout, stderr = run.communicate(timeout=60)
    finally:
        if run.poll() is None:
            run.kill()
            run.communicate()
        camera.close()
    assert run.returncode == 130 and "Traceback" not in stderr
    assert "frames (interrupted)" in stdout
