"""``handtrack bench``: identical results whatever --jobs, resumable, table matches the JSON."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import alive, children, saved_runs, wait_for
from user_trackers import INSIDE

from handsim.cli import main
from handsim.eval.bench import tables
from handsim.eval.bench.runner import bench

TRACKERS = ["htfoa", "fof", "msepf", "camshift"]
TESTS = Path(__file__).resolve().parents[3]  # on the path of a bench run in a subprocess
#: A sequence no test waits for: at tens of ms a frame, it runs for minutes.
ENDLESS = 'frames = 3000\nseed = 9\nperson = "jun"\n'


@pytest.fixture
def suite(tiny_suite):
    return tiny_suite("abc", frames=20)


def _scores(results):
    """Everything but the measured times."""
    runs = [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in results["runs"]]
    return {**results, "runs": runs}


@pytest.mark.slow  # a spawn pool: its start alone takes seconds
def test_jobs_1_and_2_give_the_same_results(suite, tmp_path):
    one = bench(str(suite), TRACKERS, jobs=1, out=tmp_path / "one")
    two = bench(str(suite), TRACKERS, jobs=2, out=tmp_path / "two")
    assert _scores(one) == _scores(two)
    on_disk = json.loads((tmp_path / "two" / "results.json").read_text())
    assert _scores(on_disk) == _scores(two)
    assert len(one["runs"]) == 12
    for key in ("suite", "trackers", "sequences", "runs", "by_type", "paper"):
        assert key in on_disk
    run = on_disk["runs"][0]
    for key in ("sequence", "type", "tracker", "frames", "tracked_frames", "on_hand_fraction",
                "precision_20px", "mean_center_error_px", "ms_per_frame", "lost_at",
                "lost_cause"):
        assert key in run


@pytest.mark.slow
def test_a_killed_run_resumes_and_ends_with_the_same_results(suite, tmp_path):
    full = bench(str(suite), TRACKERS, jobs=1, out=tmp_path / "full")
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite), "--jobs", "1",
           "--trackers", ",".join(TRACKERS), "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wait_for(lambda: saved_runs(out), "the bench to save its first sequence")
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = json.loads((out / "results.json").read_text())
    assert 0 < len(partial["runs"]) < 12
    resumed = bench(str(suite), TRACKERS, jobs=1, out=out, resume=True)
    assert _scores(resumed) == _scores(full)


def test_the_printed_table_matches_the_json(suite, tmp_path, capsys):
    assert main(["bench", "--suite", str(suite), "--jobs", "1", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    results = json.loads((tmp_path / "results.json").read_text())
    assert tables.parse_table2(printed) == results["by_type"]
    assert (tmp_path / "table2.png").stat().st_size > 10_000
    assert (tmp_path / "precision.png").stat().st_size > 10_000


def test_sweep_writes_figure3(suite, tmp_path, capsys):
    assert main(["sweep", "htfoa", "n_nby", "5,20", "--suite", str(suite), "--jobs", "1",
                 "--out", str(tmp_path)]) == 0
    fig3 = json.loads((tmp_path / "figure3.json").read_text())
    assert fig3["values"] == [5, 20] and len(fig3["heights"]) == 2
    assert max(max(col) for col in zip(*fig3["heights"], strict=True)) == 1.0
    assert (tmp_path / "figure3.png").exists()
    assert "| n_nby |" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["bench", "--suite", "nope"], "unknown suite 'nope'"),
    (["bench", "--trackers", "htfoa,kcf"], "unknown tracker 'kcf'"),
    (["sweep", "htfoa", "n_nby", "0"], "HTFOAParams.n_nby must be in"),
    (["sweep", "htfoa", "wobble", "1"], "has no parameter 'wobble'"),
])
def test_bad_suite_tracker_or_parameter_is_a_one_line_error(tmp_path, capsys, args, message):
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_ctrl_c_stops_a_parallel_bench_at_once_and_keeps_what_finished(suite, tmp_path,
                                                                     interruptible, sig):
    (suite / "endless.toml").write_text(ENDLESS)  # longest, so first: running at the signal
    out = tmp_path / "interrupted"
    proc = interruptible([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                          "--jobs", "2", "--trackers", ",".join(TRACKERS), "--out", str(out)],
                         stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: saved_runs(out), "the bench to save its first sequence")
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)  # bounds the test; the endless run takes minutes
    finally:
        proc.kill()
    assert proc.returncode == 130
    assert "interrupted" in err and "Traceback" not in err
    saved = saved_runs(out)
    assert saved and len(saved) % len(TRACKERS) == 0  # whole sequences only
    assert "endless" not in {r["sequence"] for r in saved}  # stopped, not run to its end


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_workers_exit_when_the_bench_is_killed(tmp_path):
    suite, inside = tmp_path / "suite", tmp_path / "inside"
    suite.mkdir()
    inside.mkdir()
    for name in ("endless1", "endless2"):  # one for each worker
        (suite / f"{name}.toml").write_text(ENDLESS)
    path = os.pathsep.join(p for p in (str(TESTS), os.environ.get("PYTHONPATH")) if p)
    env = {**os.environ, "PYTHONPATH": path, INSIDE: str(inside)}
    proc = subprocess.Popen([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                             "--jobs", "2", "--trackers", "user_trackers:Announces,htfoa",
                             "--out", str(tmp_path / "killed")], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        busy = wait_for(lambda: len(list(inside.iterdir())) == 2 and {
            int(p.name) for p in inside.iterdir()}, "both workers to start a sequence")
        workers = [c for c in children(proc.pid) if alive(c)]  # and spawn's resource tracker
        assert busy <= set(workers)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    wait_for(lambda: not any(alive(w) for w in workers), "the orphaned workers to exit")
