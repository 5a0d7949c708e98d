"""Paths OpenCV cannot take: a name with a byte that is not UTF-8 (OpenCV would crash the
process), a FIFO, socket or device given as a file (OpenCV would block on it, deaf to signals).
Each is refused in one line, exit 2, before any work, and leaves no file behind.

The cases that crashed or hung run in a child process with a timeout, so that such a failure
fails the test instead of ending or stalling the test run."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from handsim.cli import main

#: [s] a generous bound on one short command in a child process (it bounds a hang).
TIMEOUT_S = 120
BAD = b"caf\xe9"  # Latin-1 "cafe" with an accent: not UTF-8


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> Path:
    """c.mp4, c.csv and frames/ of a 6-frame clip, and s.toml, its scenario."""
    d = tmp_path_factory.mktemp("clip")
    (d / "s.toml").write_text('frames = 6\nseed = 3\nperson = "wei"\n')
    assert main(["render", str(d / "s.toml"), "--out", str(d / "c.mp4"), "--truth",
                 str(d / "c.csv"), "--frames", str(d / "frames")]) == 0
    return d


def _inputs(clip: Path, d: Path) -> None:
    """The clip's files in ``d``, with copies under names that are not UTF-8 and a FIFO."""
    for name in ("s.toml", "c.mp4", "c.csv"):
        shutil.copy(clip / name, d / name)
    raw = os.fsencode(d)
    shutil.copy(clip / "c.mp4", os.fsdecode(raw + b"/" + BAD + b".mp4"))
    folder = d / "odd_frames"
    folder.mkdir()
    shutil.copy(clip / "frames" / "000000.png", os.fsdecode(os.fsencode(folder) + b"/"
                                                            + BAD + b".png"))
    os.mkfifo(d / "pipe.mp4")


def _run(d: Path, argv: list[bytes]) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "handsim.cli", *argv], cwd=d,
                          capture_output=True, timeout=TIMEOUT_S)


def _one_line(proc: subprocess.CompletedProcess) -> str:
    err = proc.stderr.decode("utf-8", "replace").strip()
    assert proc.returncode == 2, err
    assert "Traceback" not in err and len(err.splitlines()) == 1, err
    return err


TRACK = b"track --init 1,1,40,40 --out t.csv --source "
CASES = [  # id, argv (with BAD for the odd name), what the line says
    ("render_out", b"render s.toml --truth o.csv --out BAD.mp4", "not UTF-8"),
    ("render_frames", b"render s.toml --out o.mp4 --truth o.csv --frames BAD", "not UTF-8"),
    ("render_preview", b"render s.toml --out o.mp4 --truth o.csv --preview BAD.png",
     "not UTF-8"),
    ("score_video", b"score --truth c.csv --video BAD.mp4", "not UTF-8"),
    ("score_folder", b"score --truth c.csv --video odd_frames", "not UTF-8"),
    ("track_source", TRACK + b"BAD.mp4", "not UTF-8"),
    ("track_video", TRACK + b"c.mp4 --video BAD.mp4", "not UTF-8"),
    ("postures_out", b"postures s.toml --out BAD.png", "not UTF-8"),
    ("track_fifo", TRACK + b"pipe.mp4", "FIFO"),
    ("score_fifo", b"score --truth c.csv --video pipe.mp4", "FIFO"),
    ("record_plate_fifo", b"record-plate --out plate --source pipe.mp4", "FIFO"),
    ("render_plate_fifo", b"render s.toml --out o.mp4 --truth o.csv --plate pipe.mp4", "FIFO"),
]


@pytest.mark.slow
@pytest.mark.parametrize("case, argv, says", CASES, ids=[c[0] for c in CASES])
def test_a_path_opencv_cannot_take_is_one_line_and_leaves_nothing(case, argv, says, clip,
                                                                   tmp_path):
    _inputs(clip, tmp_path)
    before = set(os.listdir(os.fsencode(tmp_path)))
    err = _one_line(_run(tmp_path, argv.replace(b"BAD", BAD).split()))
    assert says in err, err
    assert set(os.listdir(os.fsencode(tmp_path))) == before  # no output, no .partial file


LIBRARY = {  # id: a library call given a name OpenCV cannot take, and what the error says
    "open_source_fifo": ("from tracker.live.sources import open_source\n"
                         "open_source('pipe.mp4')", "SourceError", "FIFO"),
    "open_source_odd": ("from tracker.live.sources import open_source\n"
                        "open_source(os.fsdecode(b'caf\\xe9.mp4'))", "SourceError", "not UTF-8"),
    "read_plate_fifo": ("from handsim.io.video import read_plate\n"
                        "read_plate('pipe.mp4')", "HandsimError", "FIFO"),
    "render_clip_odd": ("from pathlib import Path\n"
                        "from handsim.env import HandTrackingEnv\n"
                        "from handsim.eval.formats.clip_writer import render_clip\n"
                        "render_clip(HandTrackingEnv('s.toml'), 3, Path(os.fsdecode("
                        "b'caf\\xe9.mp4')), Path('o.csv'), None)", "HandsimError", "not UTF-8"),
    "open_video_odd": ("from handsim.eval.formats.clip_writer import open_video\n"
                       "open_video(os.fsdecode(b'caf\\xe9.mp4'), 30, (64, 64))", "HandsimError",
                       "not UTF-8"),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(LIBRARY))
def test_library_entry_points_refuse_such_a_path(case, clip, tmp_path):
    code, kind, says = LIBRARY[case]
    _inputs(clip, tmp_path)
    before = set(os.listdir(os.fsencode(tmp_path)))
    child = ("import os, sys\ntry:\n" + "".join(f"    {line}\n" for line in code.split("\n"))
             + "except Exception as exc:\n    print(type(exc).__name__, exc)\n")
    proc = subprocess.run([sys.executable, "-c", child], cwd=tmp_path, capture_output=True,
                          text=True, timeout=TIMEOUT_S)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(kind) and says in proc.stdout, proc.stdout
    assert set(os.listdir(os.fsencode(tmp_path))) == before


@pytest.mark.parametrize("which", ["socket", "device"])
def test_a_socket_or_a_device_as_a_source_is_named_for_what_it_is(which, clip, tmp_path,
                                                                  capsys):
    if which == "socket":
        sock = socket.socket(socket.AF_UNIX)
        sock.bind(str(tmp_path / "cam.mp4"))
        source, says = str(tmp_path / "cam.mp4"), "is a socket"
    else:
        sock, source, says = None, "/dev/zero", "is a device"
    try:
        with pytest.raises(SystemExit) as exit_:
            main(["track", "--source", source, "--init", "1,1,40,40", "--out",
                  str(tmp_path / "t.csv")])
    finally:
        if sock is not None:
            sock.close()
    err = capsys.readouterr().err.strip()
    assert exit_.value.code == 2 and len(err.splitlines()) == 1, err
    assert says in err and "/dev/videoN" in err, err
    assert not (tmp_path / "t.csv").exists()
