"""``handtrack twin``: a clip, its truth and landmarks in; a scenario that loads and renders out;
every mistake one line and exit 2, no input overwritten."""

from __future__ import annotations

import subprocess
import sys

import pytest

from handsim.cli import main
from handsim.world.scenario import load_scenario


def test_twin_writes_a_scenario_that_loads(clip_folder, tmp_path, capsys):
    folder = clip_folder(12)
    out = tmp_path / "twin.toml"
    assert main(["twin", "--video", str(folder), "--truth", str(folder / "truth.csv"),
                 "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "no face found in clip: the twin draws none" in lines
    assert lines[-1] == f"wrote {out}"
    s = load_scenario(out)
    assert s.frames == 12 and s.motion.kind == "replay" and s.motion.curl is not None


@pytest.mark.parametrize("case, says", [
    ("out_is_landmarks", "would overwrite the input --landmarks"),
    ("out_is_a_folder", "is a folder"),
    ("no_video", "--video"),
    ("no_truth", "--truth"),
    ("bad_landmarks", "not a landmark file"),
    ("short_truth", "rows but"),
    ("plate_with_hand", "hold the hand (frame 0)"),
    ("plate_past_end", "has 12 frames"),
    ("not_toml", "must end in .toml"),
])
def test_mistakes_are_one_line_and_exit_2(clip_folder, tmp_path, capsys, case, says):
    folder = clip_folder(12)
    truth, marks = folder / "truth.csv", folder / "landmarks.csv"
    argv = {"video": str(folder), "truth": str(truth), "out": str(tmp_path / "t.toml")}
    extra: list[str] = []
    if case == "out_is_landmarks":  # a landmark file with a .toml name
        named = tmp_path / "marks.toml"
        named.write_bytes(marks.read_bytes())
        argv["out"], extra = str(named), ["--landmarks", str(named)]
    elif case == "out_is_a_folder":
        (tmp_path / "d.toml").mkdir()
        argv["out"] = str(tmp_path / "d.toml")
    elif case == "no_video":
        argv["video"] = str(tmp_path / "none")
    elif case == "no_truth":
        argv["truth"] = str(tmp_path / "none.csv")
    elif case == "bad_landmarks":
        bad = tmp_path / "bad.csv"
        bad.write_bytes(b"\xff\xfe\x00garbage")
        extra = ["--landmarks", str(bad)]
    elif case == "short_truth":
        short = tmp_path / "short.csv"
        short.write_text("\n".join(truth.read_text().splitlines()[:-1]) + "\n")
        argv["truth"] = str(short)
    elif case == "plate_with_hand":
        extra = ["--plate-frames", "0:3"]
    elif case == "plate_past_end":
        extra = ["--plate-frames", "5:20"]
    elif case == "not_toml":
        argv["out"] = str(tmp_path / "t.txt")
    before = truth.read_bytes(), marks.read_bytes()
    code = main(["twin", "--video", argv["video"], "--truth", argv["truth"], "--out",
                 argv["out"], *extra])
    err = capsys.readouterr().err.strip()
    assert code == 2 and says in err and len(err.splitlines()) == 1, err
    assert (truth.read_bytes(), marks.read_bytes()) == before
    assert not (tmp_path / "t.toml").exists() and not (tmp_path / "t.plate").exists()


@pytest.mark.slow
def test_a_twin_renders_with_handtrack_render(clip_folder, tmp_path):
    folder = clip_folder(12)
    twin = tmp_path / "twin.toml"
    assert main(["twin", "--video", str(folder), "--truth", str(folder / "truth.csv"),
                 "--out", str(twin)]) == 0
    run = subprocess.run([sys.executable, "-m", "handsim.cli", "render", str(twin), "--out",
                          str(tmp_path / "twin.mp4"), "--truth", str(tmp_path / "twin.csv")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert len((tmp_path / "twin.csv").read_text().splitlines()) == 13
