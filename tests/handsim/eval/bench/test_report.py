"""``report.html``: one self-contained page showing where each tracker lost the hand."""

from __future__ import annotations

import base64
import contextlib
import io
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from PIL import Image

from handsim.cli import main
from handsim.eval.bench import failure_strips as fs
from handsim.eval.bench import report
from handsim.eval.bench import report_losses as rl

#: quick/101 cut short: the hand moves at once; HoldStill loses it, the guided flock keeps it.
LOSER, KEEPER = "user_trackers:HoldStill", "guided"
SCENARIO = ('frames = 45\nseed = 6\nperson = "wei"\nsleeves = "short"\n[motion]\n'
            'kind = "across_face"\nspeed = "quick"\nposture_change = false\n')


@pytest.fixture(scope="module")
def printed(tmp_path_factory) -> tuple[Path, str]:
    """The folder a short ``handtrack bench`` wrote (one lost run, one kept), and its output."""
    root = tmp_path_factory.mktemp("report")
    suite = root / "suite"
    suite.mkdir()
    (suite / "wave.toml").write_text(SCENARIO)
    out = root / "out"
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        assert main(["bench", "--suite", str(suite), "--trackers", f"{LOSER},{KEEPER}",
                     "--jobs", "1", "--out", str(out)]) == 0
    return out, text.getvalue()


@pytest.fixture
def benched(printed) -> Path:
    return printed[0]


def _runs(out: Path) -> dict[str, dict]:
    return {r["tracker"]: r for r in json.loads((out / "results.json").read_text())["runs"]}


def _data(html: str, kind: str, name: str) -> bytes:
    """The bytes of the inline ``kind`` image (strip or clip) of the run ``name``."""
    got = re.search(rf'<img class="{kind}" src="data:image/\w+;base64,([^"]+)" alt="{kind} '
                    rf'of {re.escape(name)}">', html)
    assert got, f"no {kind} of {name}"
    return base64.b64decode(got.group(1))


@pytest.mark.slow
def test_the_report_shows_a_strip_and_a_looping_clip_of_each_lost_run(printed):
    benched, said = printed
    page = benched / "report.html"
    html = page.read_text()
    runs = _runs(benched)
    assert runs[LOSER]["lost_at"] is not None and runs[KEEPER]["lost_at"] is None
    lost = fs.stem(runs[LOSER]["sequence"], runs[LOSER]["seed"], LOSER)
    kept = fs.stem(runs[KEEPER]["sequence"], runs[KEEPER]["seed"], KEEPER)
    strip = Image.open(io.BytesIO(_data(html, "strip", lost)))
    assert strip.format == "JPEG" and strip.width == len(fs.STRIP_OFFSETS) * fs.PANEL[0]
    clip = Image.open(io.BytesIO(_data(html, "clip", lost)))
    assert clip.format == "WEBP" and clip.n_frames > 10 and clip.info["loop"] == 0
    assert f"of {kept}" not in html and not (benched / fs.FAILURES / f"{kept}.webp").exists()
    # The same pictures stand beside results.json, for --resume and other pages.
    assert (benched / fs.FAILURES / f"{lost}{fs.STRIP}").read_bytes() == _data(html, "strip",
                                                                                   lost)
    assert f'href="#loss-{lost}"' in html and "kept, " in html
    assert "Table 2" in html and "Precision per tracker" in html
    # One file, nothing fetched.
    assert not re.search(r"https?://", html, re.I) and " src=\"data:" in html
    assert not re.search(r'(src|href)="(?!data:|#)', html)
    assert len(html.encode()) <= rl.MAX_BYTES
    assert f"{page}" in said.splitlines()[-1]  # named with the other files the bench wrote


@pytest.mark.slow
def test_two_benches_of_the_same_run_draw_the_same_pictures(benched, tmp_path):
    again = tmp_path / "again"
    suite = tmp_path / "suite"
    suite.mkdir()
    (suite / "wave.toml").write_text(SCENARIO)
    assert main(["bench", "--suite", str(suite), "--trackers", f"{LOSER},{KEEPER}", "--jobs",
                 "1", "--out", str(again)]) == 0
    for path in sorted((benched / fs.FAILURES).iterdir()):
        assert (again / fs.FAILURES / path.name).read_bytes() == path.read_bytes(), path.name


@pytest.mark.slow
def test_a_resumed_bench_keeps_the_pictures_and_a_forced_one_replaces_them(tmp_path):
    suite = tmp_path / "suite"
    suite.mkdir()
    (suite / "wave.toml").write_text(SCENARIO)
    out = tmp_path / "out"
    args = ["bench", "--suite", str(suite), "--trackers", LOSER, "--jobs", "1", "--out",
            str(out)]
    assert main(args) == 0
    pictures = {p.name: p.read_bytes() for p in (out / fs.FAILURES).iterdir()}
    assert len(pictures) == 2
    assert main([*args, "--resume"]) == 0  # nothing left to run: the pictures stay
    assert {p.name: p.read_bytes() for p in (out / fs.FAILURES).iterdir()} == pictures
    assert 'class="clip"' in (out / "report.html").read_text()
    stale = out / fs.FAILURES / f"other-1-x{fs.CLIP}"
    stale.write_bytes(b"an older run's clip")
    assert main([*args, "--force"]) == 0
    assert not stale.exists() and sorted(p.name for p in (out / fs.FAILURES).iterdir()) == \
        sorted(pictures)


@pytest.mark.slow
def test_the_report_is_a_function_of_the_results_and_their_pictures(benched):
    results = json.loads((benched / "results.json").read_text())
    first = report.bench_page(results, benched)
    assert report.bench_page(results, benched) == first
    assert (benched / "report.html").read_text() == first


def _results(tracker: str, failed: str | None = None, lost_at: int | None = 12) -> dict:
    run = {"sequence": "s/1", "seed": 3, "type": "100", "tracker": tracker, "frames": 40,
           "start": 2, "tracked_frames": 0 if failed else 10, "judged_frames": 38,
           "on_hand_fraction": 0.25, "precision_20px": 0.5, "ms_per_frame": 1.0,
           "precision_curve": [0.5] * 26, "mean_center_error_px": 30.0, "lost_at": lost_at,
           "lost_cause": "failed" if failed else "quick_motion"}
    if failed:
        run["failed"] = failed
    return {"suite": "<b>suite</b>", "criterion": "hull", "trackers": [tracker],
            "sequences": [{"name": "s/1", "type": "100", "frames": 40, "seeds": [3]}],
            "frames_by_type": {"100": 40}, "by_type": {tracker: {"100": 10}}, "runs": [run],
            "intervals": {}}


HOSTILE = '<script>alert("x")</script>'


def test_tracker_names_and_failure_lines_are_escaped(tmp_path):
    html = report.bench_page(_results(HOSTILE, failed=f"tracker {HOSTILE}: <img src=x "
                                                         "onerror=alert(1)>"), tmp_path)
    assert "<script>alert" not in html and "<img src=x" not in html
    assert "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;" in html
    assert "&lt;img src=x onerror=alert(1)&gt;" in html and "&lt;b&gt;suite" in html
    lost = report.bench_page(_results(HOSTILE), tmp_path)
    assert "<script>alert" not in lost and "lost at 12" in lost


def test_a_loss_without_pictures_on_disk_says_how_to_draw_them(tmp_path):
    html = report.bench_page(_results("camshift"), tmp_path)
    assert "Not on disk" in html and "failures/s_1-3-camshift.jpg" in html
    assert 'class="strip"' not in html


def test_past_the_size_cap_the_report_says_how_many_strips_it_left_out(tmp_path,
                                                                          monkeypatch):
    results = _results("camshift")
    base = results["runs"][0]
    results["runs"] = [{**base, "seed": s} for s in range(3)]
    results["sequences"][0]["seeds"] = [0, 1, 2]
    folder = tmp_path / fs.FAILURES
    folder.mkdir()
    for s in range(3):
        for suffix in (fs.STRIP, fs.CLIP):
            (folder / (fs.stem("s/1", s, "camshift") + suffix)).write_bytes(bytes(30_000))
    full = report.bench_page(results, tmp_path)
    assert full.count('class="strip"') == 3 and "left out" not in full
    # Room for about one and a half losses' pictures: one drawn, two listed.
    monkeypatch.setattr(rl, "LEFT_OUT_BASE", 0)
    html = rl.losses(results, tmp_path, budget=3 * 3 * rl.LEFT_OUT_ROW + 130_000)
    assert html.count('class="strip"') == 1
    assert "1 of 3 losses are drawn here; 2 are left out" in html
    assert html.count(f"{fs.FAILURES}/s_1-") >= 4  # the drawn one's files and the two left out


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("chromium") is None, reason="needs chromium")
def test_chromium_shows_the_report_with_every_image_decoded(benched, tmp_path):
    page = (benched / "report.html").resolve()
    flags = ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]
    dom = subprocess.run([*flags, "--dump-dom", page.as_uri()], capture_output=True,
                         text=True, timeout=120).stdout
    decoded = re.search(r'data-images="(\d+)/(\d+)"', dom)
    assert decoded, "the page's script did not run"
    assert decoded.group(1) == decoded.group(2) and int(decoded.group(2)) >= 4  # plots, strip,
    # clip
    shot = tmp_path / "report.png"
    subprocess.run([*flags, f"--screenshot={shot}", "--window-size=1280,2000", page.as_uri()],
                   capture_output=True, timeout=120)
    img = Image.open(shot).convert("RGB")
    assert img.size == (1280, 2000)
    colours = img.resize((64, 100)).getcolors(64 * 100)
    assert colours is not None and len(colours) > 200  # tables and frames, not a blank page
