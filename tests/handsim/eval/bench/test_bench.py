"""``handtrack bench``: identical results whatever --jobs, resumable, table matches the JSON."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from handsim.cli import main
from handsim.eval.bench import tables
from handsim.eval.bench.runner import bench

TRACKERS = ["htfoa", "fof", "msepf", "camshift"]


@pytest.fixture
def suite(tiny_suite):
    return tiny_suite("abc", frames=40)


def _scores(results):
    """Everything but the measured times."""
    runs = [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in results["runs"]]
    return {**results, "runs": runs}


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


def _wait_for_runs(out, timeout=120.0) -> None:
    """Until a running bench has saved its first finished sequence in ``out``."""
    deadline = time.monotonic() + timeout
    path = out / "results.json"
    while time.monotonic() < deadline:
        if path.exists() and json.loads(path.read_text())["runs"]:
            return
        time.sleep(0.05)
    raise AssertionError(f"no run saved in {path} within {timeout} s")


def test_a_killed_run_resumes_and_ends_with_the_same_results(suite, tmp_path):
    full = bench(str(suite), TRACKERS, jobs=1, out=tmp_path / "full")
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite), "--jobs", "1",
           "--trackers", ",".join(TRACKERS), "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _wait_for_runs(out)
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
def test_bad_suite_tracker_or_parameter_is_a_one_line_error(tmp_path, args, message):
    p = subprocess.run([sys.executable, "-m", "handsim.cli", *args, "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in p.stderr


def _long_suite(suite):
    for name in ("long1", "long2", "long3"):  # the work still running when the signal lands
        (suite / f"{name}.toml").write_text('frames = 600\nseed = 9\nperson = "jun"\n')


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_ctrl_c_stops_a_parallel_bench_at_once_and_keeps_what_finished(suite, tmp_path,
                                                                     interruptible, sig):
    _long_suite(suite)
    out = tmp_path / "interrupted"
    proc = interruptible([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                          "--jobs", "2", "--trackers", ",".join(TRACKERS), "--out", str(out)],
                         stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    _wait_for_runs(out)
    sent = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and time.monotonic() - sent < 10
    assert "interrupted" in err and "Traceback" not in err
    saved = json.loads((out / "results.json").read_text())["runs"]
    assert saved and len(saved) % len(TRACKERS) == 0  # whole sequences only


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_workers_exit_when_the_bench_is_killed(suite, tmp_path):
    for name in ("long1", "long2"):  # each would take half a minute to finish
        (suite / f"{name}.toml").write_text('frames = 3000\nseed = 9\nperson = "jun"\n')
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                             "--jobs", "2", "--out", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(_children(proc.pid)) < 3:
        time.sleep(0.1)
    time.sleep(3)  # the workers are busy with the long sequences now
    workers = [c for c in _children(proc.pid) if _alive(c)]
    assert len(workers) >= 2  # the pool's workers (and the spawn resource tracker)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 3
    while time.monotonic() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.1)
    assert not [w for w in workers if _alive(w)]
