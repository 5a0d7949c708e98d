"""Hostile and mistaken command lines: each is refused in one line (exit 2, no traceback) or
handled, and never changes a file that existed before the command ran."""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from handsim.cli import main
from handsim.eval.formats.masks import save_masks

TINY = """frames = {frames}
seed = 3
person = "wei"
sleeves = "short"
{extra}
[motion]
kind = "across_face"
speed = "slow"
{motion}
"""


def tiny(path: Path, frames: int = 12, extra: str = "", motion: str = "") -> Path:
    path.write_text(TINY.format(frames=frames, extra=extra, motion=motion))
    return path


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> Path:
    """A rendered 30-frame clip: c.mp4, c.csv, m.npz, frames/, s.toml."""
    d = tmp_path_factory.mktemp("clip")
    tiny(d / "s.toml", frames=30)
    assert main(["render", str(d / "s.toml"), "--out", str(d / "c.mp4"), "--truth",
                 str(d / "c.csv"), "--masks", str(d / "m.npz"), "--frames",
                 str(d / "frames")]) == 0
    return d


def _truth_rows(clip: Path) -> list[str]:
    return (clip / "c.csv").read_text().splitlines()


def _edit_first_visible(clip: Path, cells: dict[int, str]) -> str:
    lines = _truth_rows(clip)
    for i, line in enumerate(lines[1:], 1):
        parts = line.split(",")
        if parts[7] == "1":
            for k, v in cells.items():
                parts[k] = v
            lines[i] = ",".join(parts)
            break
    return "\n".join(lines) + "\n"


def _setup(case: str, clip: Path, d: Path) -> None:  # noqa: C901 (one branch per case)
    """Make the inputs case ``case`` needs in ``d``."""
    for name in ("c.mp4", "c.csv", "m.npz", "s.toml"):
        shutil.copy(clip / name, d / name)
    if case == "old_frames":
        (d / "frames").mkdir()
        (d / "frames" / "000000.png").write_bytes(b"an older run's frame")
    elif case == "frames_is_file":
        (d / "frames").write_text("not a folder")
    elif case == "not_utf8":
        (d / "bad.toml").write_bytes("frames = 10 # caf\xe9\n".encode("latin-1"))
    elif case == "binary":
        (d / "bad.toml").write_bytes(bytes(range(256)) * 4)
    elif case in ("interval", "pause", "span"):
        motion = {"interval": "posture_interval_s = [3.0, 0.5]", "pause": "pause_s = [5.0, 0.0]",
                  "span": ""}[case]
        extra = "[lighting]\ngain_end = 0.5\nchange_span = [0.9, 0.1]\n" if case == "span" else ""
        tiny(d / "bad.toml", extra=extra, motion=motion)
    elif case in ("tiny_video", "tiny_track"):
        w = cv2.VideoWriter(str(d / "tiny.mp4"), cv2.VideoWriter_fourcc(*"mp4v"), 30, (8, 8))
        for _ in range(5):
            w.write(np.full((8, 8, 3), 128, np.uint8))
        w.release()
        (d / "tiny.csv").write_text("frame,cx,cy,x,y,w,h,visible\n" + "".join(
            f"{k},4,4,0,0,8,8,1\n" for k in range(5)))
    elif case == "nan_first_box":
        (d / "c.csv").write_text(_edit_first_visible(clip, {3: "nan", 4: "nan"}))
    elif case == "box_outside":
        (d / "c.csv").write_text(_edit_first_visible(clip, {3: "900", 4: "700"}))
    elif case == "box_tiny":
        (d / "c.csv").write_text(_edit_first_visible(clip, {5: "2", 6: "2"}))
    elif case == "visible5":
        lines = _truth_rows(clip)
        lines[5] = ",".join(lines[5].split(",")[:7] + ["5"])
        (d / "c.csv").write_text("\n".join(lines) + "\n")
    elif case == "header_only":
        (d / "c.csv").write_text(_truth_rows(clip)[0] + "\n")
    elif case == "extra_rows":
        lines = _truth_rows(clip)
        last = lines[-1].split(",")
        lines.append(",".join([str(int(last[0]) + 1)] + last[1:]))
        (d / "c.csv").write_text("\n".join(lines) + "\n")
    elif case == "few_masks":
        save_masks(d / "m.npz", [np.zeros((480, 640), bool)] * 5)
    elif case == "mask_shape":
        save_masks(d / "m.npz", [np.zeros((240, 320), bool)] * 30)
    elif case.startswith("resume_"):
        (d / "res").mkdir()
        content = {"resume_list": b"[]", "resume_null": b"null", "resume_keys": b'{"suite": "x"}',
                   "resume_binary": bytes(range(256))}.get(case)
        if content is not None:
            (d / "res" / "results.json").write_bytes(content)
    elif case == "same_name":
        (d / "suite").mkdir()
        tiny(d / "suite" / "a.toml", extra='name = "twin"')
        tiny(d / "suite" / "b.toml", extra='name = "twin"')


def _bench_run(d: Path) -> None:
    """A finished bench of one tracker on a one-scenario suite, in d/res."""
    (d / "suite").mkdir(exist_ok=True)
    tiny(d / "suite" / "a.toml")
    assert main(["bench", "--suite", str(d / "suite"), "--trackers", "camshift", "--jobs", "1",
                 "--out", str(d / "res")]) == 0


CASES = [  # id, argv (D: the case's folder), exit code, stderr pattern
    ("same_out_truth", "render D/s.toml --out D/same.mp4 --truth D/same.mp4", 2,
     r"must end in .csv"),
    ("same_truth_masks", "render D/s.toml --out D/x.mp4 --truth D/x.csv --masks D/x.csv",
     2, r"must end in .npz"),
    ("track_over_source", "track --source D/c.mp4 --init 1,1,50,50 --out D/c.mp4", 2,
     r"would overwrite the input --source"),
    ("video_over_source", "track --source D/c.mp4 --init 1,1,50,50 --out D/t.csv --video D/c.mp4",
     2, r"would overwrite the input --source"),
    ("out_is_video", "track --source D/c.mp4 --init 1,1,50,50 --out D/v.mp4 --video D/v.mp4", 2,
     r"are the same file"),
    ("old_frames", "render D/s.toml --out D/o.mp4 --truth D/o.csv --frames D/frames", 2,
     r"already holds files"),
    ("frames_is_file", "render D/s.toml --out D/o.mp4 --truth D/o.csv --frames D/frames", 2,
     r"is a file"),
    ("not_utf8", "render D/bad.toml --out D/o.mp4 --truth D/o.csv", 2, r"not a text file"),
    ("binary", "render D/bad.toml --out D/o.mp4 --truth D/o.csv", 2, r"not a text file"),
    ("interval", "render D/bad.toml --out D/o.mp4 --truth D/o.csv", 2, r"low <= high"),
    ("pause", "render D/bad.toml --out D/o.mp4 --truth D/o.csv", 2, r"low <= high"),
    ("span", "render D/bad.toml --out D/o.mp4 --truth D/o.csv", 2, r"change_span.*low <= high"),
    ("truth_is_folder", "render D/s.toml --out D/o.mp4 --truth D", 2, r"must end in .csv"),
    ("truth_folder_csv", "render D/s.toml --out D/o.mp4 --truth D/dir.csv", 2, r"is a folder"),
    ("out_unwritable", "render D/s.toml --out /proc/o.mp4 --truth D/o.csv", 2, r"cannot write"),
    ("out_no_folder", "render D/s.toml --out D/nope/o.mp4 --truth D/o.csv", 2, r"does not exist"),
    ("preview_txt", "render D/s.toml --out D/o.mp4 --truth D/o.csv --preview D/x.txt", 2,
     r"must end in .png"),
    ("seed_negative", "render D/s.toml --seed -1 --out D/o.mp4 --truth D/o.csv", 2,
     r"--seed: must be a whole number"),
    ("tiny_video", "score --video D/tiny.mp4 --truth D/tiny.csv", 2, r"at least 16x16"),
    ("tiny_track", "track --source D/tiny.mp4 --init 0,0,8,8 --out D/t.csv", 2, r"at least 16x16"),
    ("port_high", "track --source D/c.mp4 --out D/t.csv --view --port 99999", 2, r"--port"),
    ("port_negative", "track --source D/c.mp4 --out D/t.csv --view --port -1", 2, r"--port"),
    ("nan_first_box", "score --video D/c.mp4 --truth D/c.csv", 0, r"^$"),
    ("box_outside", "score --video D/c.mp4 --truth D/c.csv", 2, r"start box"),
    ("box_tiny", "score --video D/c.mp4 --truth D/c.csv", 2, r"start box"),
    ("few_masks", "score --video D/c.mp4 --truth D/c.csv --masks D/m.npz", 2, r"5 masks"),
    ("mask_shape", "score --video D/c.mp4 --truth D/c.csv --masks D/m.npz", 2, r"320x240 masks"),
    ("visible5", "score --video D/c.mp4 --truth D/c.csv", 2, r"visible must be a fraction"),
    ("header_only", "score --video D/c.mp4 --truth D/c.csv", 2, r"no rows"),
    ("extra_rows", "score --video D/c.mp4 --truth D/c.csv", 2, r"31 rows but .* 30 frames"),
    ("resume_list", "bench --suite quick --out D/res --resume", 2, r"not an object"),
    ("resume_null", "bench --suite quick --out D/res --resume", 2, r"not an object"),
    ("resume_keys", "bench --suite quick --out D/res --resume", 2, r"schema_version"),
    ("resume_binary", "bench --suite quick --out D/res --resume", 2, r"not JSON"),
    ("resume_and_force", "bench --suite quick --out D/res --resume --force", 2, r"give one"),
    ("sweep_float", "sweep htfoa n_nby 5.5 --suite quick --out D/sw", 2, r"whole number"),
    ("trackers_twice", "bench --trackers htfoa,htfoa --out D/res", 2, r"named twice"),
    ("trackers_empty", "bench --trackers , --out D/res", 2, r"no tracker given"),
    ("same_name", "bench --suite D/suite --out D/res", 2, r"both named 'twin'"),
    ("masks_txt", "render D/s.toml --out D/o.mp4 --truth D/o.csv --masks D/out.txt", 2,
     r"must end in .npz"),
    ("bad_tracker", "score --video D/c.mp4 --truth D/c.csv --tracker nope", 2, r"unknown tracker"),
    ("bad_params", "score --video D/c.mp4 --truth D/c.csv --params {nope", 2, r"not JSON"),
    ("baseline_missing", "bench --out D/res --baseline D/nope.json", 2, r"nope.json"),
    ("baseline_is_out", "bench --out D/res --baseline D/res/results.json", 2,
     r"would overwrite the input --baseline"),
]


def _hashes(d: Path) -> dict[str, str]:
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in d.rglob("*")
            if p.is_file()}


@pytest.mark.parametrize("case, argv, code, pattern", CASES, ids=[c[0] for c in CASES])
def test_a_mistake_is_one_line_and_touches_no_input(case, argv, code, pattern, clip, tmp_path,
                                                    capsys):
    _setup(case, clip, tmp_path)
    if case == "truth_folder_csv":
        (tmp_path / "dir.csv").mkdir()
    before = _hashes(tmp_path)
    args = [a.replace("D", str(tmp_path), 1) if a.startswith("D") else a for a in argv.split()]
    try:
        got = main(args)
    except SystemExit as exc:  # argparse's usage errors
        got = exc.code
    err = capsys.readouterr().err.strip()
    assert got == code, err
    assert "Traceback" not in err
    assert len(err.splitlines()) <= 1, err
    assert __import__("re").search(pattern, err), err
    after = _hashes(tmp_path)
    assert {p: h for p, h in after.items() if p in before} == before


def test_a_folder_of_another_run_is_refused_then_replaced_with_force(tmp_path, capsys):
    _bench_run(tmp_path)
    res = tmp_path / "res"
    saved = (res / "results.json").read_bytes()
    assert (res / "table2.png").exists()
    capsys.readouterr()
    assert main(["bench", "--suite", str(tmp_path / "suite"), "--trackers", "fof", "--jobs", "1",
                 "--out", str(res)]) == 2
    err = capsys.readouterr().err
    assert "holds another run (trackers" in err and "--force" in err
    assert (res / "results.json").read_bytes() == saved
    assert main(["bench", "--suite", str(tmp_path / "suite"), "--trackers", "fof", "--jobs", "1",
                 "--out", str(res), "--force"]) == 0
    data = json.loads((res / "results.json").read_text())
    assert data["trackers"] == ["fof"] and data["schema_version"] >= 1


def test_resume_refuses_runs_with_impossible_values(tmp_path, capsys):
    _bench_run(tmp_path)
    path = tmp_path / "res" / "results.json"
    data = json.loads(path.read_text())
    data["runs"][0]["frames"] = 99999
    path.write_text(json.dumps(data))
    saved = path.read_bytes()
    capsys.readouterr()
    assert main(["bench", "--suite", str(tmp_path / "suite"), "--trackers", "camshift",
                 "--jobs", "1", "--out", str(tmp_path / "res"), "--resume"]) == 2
    assert "impossible values" in capsys.readouterr().err
    assert path.read_bytes() == saved


@pytest.mark.slow
def test_list_into_a_closed_pipe_is_quiet():
    proc = subprocess.run(f"{sys.executable} -m handsim.cli list | head -1", shell=True,
                          capture_output=True, text=True, timeout=120)
    assert len(proc.stdout.splitlines()) == 1
    assert "Traceback" not in proc.stderr and "Error" not in proc.stderr
