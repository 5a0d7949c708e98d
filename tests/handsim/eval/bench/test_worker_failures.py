"""The bench survives any user tracker: one that ends, kills or stalls the process it runs in
is one failed run saying what happened; the other runs finish and are saved, and signals end
the bench at once in every state, leaving no process behind."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import PATIENCE_S, alive, children, saved_runs, wait_for
from user_trackers import BROKEN, INSIDE

from handsim.eval.bench.runner import bench

TESTS = Path(__file__).resolve().parents[3]  # on the path of a bench run in a subprocess
DIES = "user_trackers:Dies"
#: Two short sequences (with the seeds and people of the shared tiny suite) and a longer one.
SHORT = {"a": 'frames = 12\nseed = 3\nperson = "wei"\nsleeves = "short"\n',
         "b": 'frames = 12\nseed = 4\nperson = "mei"\n[motion]\nspeed = "quick"\n'}
#: A long one: its default time limit (1 s a frame) outlasts any wait of these tests.
LONG = {"long": 'frames = 300\nseed = 5\nperson = "lin"\n'}
HOW = ["exit", "systemexit", "interrupt", "os_exit", "segfault", "sigkill"]
SAID = {"exit": "raised SystemExit", "systemexit": "raised SystemExit (3)",
        "interrupt": "raised KeyboardInterrupt", "os_exit": "the worker exited with status 3",
        "segfault": "the worker died (SIGSEGV)", "sigkill": "the worker died (SIGKILL)"}


def _suite(folder: Path, scenarios: dict[str, str]) -> Path:
    folder.mkdir()
    for name, text in scenarios.items():
        (folder / f"{name}.toml").write_text(text)
    return folder


@pytest.fixture(scope="module")
def short_suite(tmp_path_factory):
    """The short suite and camshift's runs on it alone (jobs 1, in this process)."""
    folder = _suite(tmp_path_factory.mktemp("s") / "suite", SHORT)
    alone = bench(str(folder), ["camshift"], jobs=1, out=folder.parent / "alone")
    return folder, _strip(alone["runs"])


def _strip(runs: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in runs]


def _env(**extra) -> dict:
    path = os.pathsep.join(p for p in (str(TESTS), os.environ.get("PYTHONPATH")) if p)
    return {**os.environ, "PYTHONPATH": path, **extra}


def _handtrack(*args, timeout=PATIENCE_S, **extra) -> subprocess.CompletedProcess:
    """``handtrack ARGS`` in a subprocess, bounded: a hang fails the test, never hangs it."""
    return subprocess.run([sys.executable, "-m", "handsim.cli", *args], env=_env(**extra),
                          capture_output=True, text=True, timeout=timeout)


def _dies(how: str, **more) -> str:
    return json.dumps({DIES: {"how": how, **more}})


def _failed_lines(err: str) -> list[str]:
    return [x for x in err.splitlines() if "failed on" in x]


def _beside_camshift(suite: Path, out: Path, how: str, *options: str):
    """``handtrack bench`` of camshift and Dies(how) on ``suite``: the one line saying how Dies
    failed, camshift's runs (as _strip keeps them) and Dies's, once the bench ended well."""
    p = _handtrack("bench", "--suite", str(suite), "--trackers", f"camshift,{DIES}", "--params",
                   _dies(how), *options, "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr
    (line,) = _failed_lines(p.stderr)
    runs = json.loads((out / "results.json").read_text())["runs"]
    return (line, _strip([r for r in runs if r["tracker"] == "camshift"]),
            [r for r in runs if r["tracker"] == DIES])


@pytest.mark.slow
@pytest.mark.parametrize("jobs", ["1", "2"])
@pytest.mark.parametrize("how", HOW)
def test_a_tracker_that_ends_its_worker_is_one_failed_run(short_suite, tmp_path, how, jobs):
    suite, alone = short_suite
    line, camshift, dead = _beside_camshift(suite, tmp_path / "out", how, "--jobs", jobs)
    assert f"tracker {DIES}: {SAID[how]}" in line and "at frame 3" in line
    assert camshift == alone
    assert len(dead) == 2 and all(r["failed"] and r["tracked_frames"] == 0 for r in dead)


@pytest.mark.slow
def test_a_ray_worker_that_dies_fails_the_runs_of_its_user_trackers(short_suite, tmp_path):
    pytest.importorskip("ray")
    suite, alone = short_suite
    line, camshift, _ = _beside_camshift(suite, tmp_path / "out", "segfault", "--executor",
                                         "ray", "--jobs", "2")
    assert f"tracker {DIES}: the Ray worker died" in line
    assert camshift == alone


@pytest.mark.slow
def test_sweep_and_stress_survive_a_segfault(short_suite, tmp_path):
    suite, _ = short_suite
    p = _handtrack("sweep", DIES, "at", "2,3", "--suite", str(suite), "--params",
                   '{"how": "segfault"}', "--jobs", "2", "--out", str(tmp_path / "sweep"))
    assert p.returncode == 0, p.stderr
    assert json.loads((tmp_path / "sweep" / "figure3.json").read_text())["values"] == [2, 3]
    p = _handtrack("stress", "--base", str(suite / "a.toml"), "--factor", "light=0.8,1.0",
                   "--trackers", f"camshift,{DIES}", "--params", _dies("segfault"), "--jobs",
                   "2", "--out", str(tmp_path / "stress"))
    assert p.returncode == 0, p.stderr
    runs = json.loads((tmp_path / "stress" / "results.json").read_text())["runs"]
    assert len(runs) == 4 and {r["tracker"] for r in runs if r.get("failed")} == {DIES}
    assert all(r["tracked_frames"] > 0 for r in runs if r["tracker"] == "camshift")


@pytest.mark.slow
def test_a_call_that_never_returns_is_stopped_at_the_time_limit(short_suite, tmp_path):
    suite, alone = short_suite
    line, camshift, _ = _beside_camshift(suite, tmp_path / "out", "hang", "--jobs", "1",
                                         "--time-limit", "2")
    assert f"tracker {DIES}: exceeded the time limit of 2 s at frame 3" in line
    assert camshift == alone


@pytest.mark.slow
def test_a_slow_tracker_shows_which_frame_it_is_at(short_suite, tmp_path):
    suite, _ = short_suite
    seen: list[str] = []
    res = bench(str(suite / "a.toml"), [DIES], jobs=1, out=tmp_path / "out",
                params={DIES: {"how": "slow", "at": 1, "seconds": 0.25}}, status=seen.append)
    assert not any(r.get("failed") for r in res["runs"])
    frames = {int(s.split(" f")[1].split("/")[0]) for s in seen if s.startswith("a f")}
    assert len(frames) > 3 and all(s.endswith("/12") for s in seen if s)


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
@pytest.mark.parametrize("sig, jobs", [(signal.SIGTERM, "1"), (signal.SIGTERM, "2"),
                                       (signal.SIGINT, "2")], ids=["term-1", "term-2", "int-2"])
def test_a_signal_ends_a_bench_stuck_in_a_tracker(tmp_path, interruptible, sig, jobs):
    suite = _suite(tmp_path / "suite", {**SHORT, **LONG})
    inside, out = tmp_path / "inside", tmp_path / "out"
    inside.mkdir()
    # stuck in the long sequence only (the short ones end before its 20th update)
    params = json.dumps({DIES: {"how": "hang", "at": 20}})
    proc = interruptible([sys.executable, "-m", "handsim.cli", "bench", "--suite", str(suite),
                          "--trackers", f"camshift,{DIES}", "--params", params, "--jobs", jobs,
                          "--out", str(out)],
                         env=_env(**{INSIDE: str(inside)}), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    try:
        stuck = wait_for(lambda: {int(p.name) for p in inside.iterdir()}, "a call to hang")
        if jobs == "2":  # the other worker finishes the short sequences meanwhile
            wait_for(lambda: len(saved_runs(out)) == 4, "the short sequences to be saved")
        workers = [c for c in children(proc.pid) if alive(c)]
        assert stuck <= set(workers)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=PATIENCE_S)  # stuck for ever, were it not stopped
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 130 and "interrupted" in err and "Traceback" not in err
    if jobs == "2":
        assert {r["sequence"] for r in saved_runs(out)} == {"a", "b"}
    wait_for(lambda: not any(alive(w) for w in workers), "the workers to end")


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_jobs_is_capped_by_the_number_of_jobs(short_suite, tmp_path):
    suite, _ = short_suite
    proc = subprocess.Popen([sys.executable, "-m", "handsim.cli", "bench", "--suite",
                             str(suite), "--trackers", "camshift", "--jobs", "40", "--out",
                             str(tmp_path / "out")], env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    counts = []
    try:
        wait_for(lambda: counts.append(len(children(proc.pid))) or proc.poll() is not None,
                 "the bench to end")
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 0
    assert 1 <= max(counts) <= 3  # 2 workers for 2 jobs, and spawn's resource tracker


@pytest.mark.slow
def test_resume_runs_a_fixed_plugins_failed_runs_again(short_suite, tmp_path, monkeypatch):
    suite, _ = short_suite
    name, out = "user_trackers:BrokenWhile", tmp_path / "out"
    monkeypatch.setenv(BROKEN, "1")
    broken = bench(str(suite), ["camshift", name], jobs=1, out=out)
    assert [bool(r.get("failed")) for r in broken["runs"]] == [False, True, False, True]
    monkeypatch.delenv(BROKEN)
    fixed = bench(str(suite), ["camshift", name], jobs=1, out=out, resume=True)
    clean = bench(str(suite), ["camshift", name], jobs=1, out=tmp_path / "clean")
    assert not any(r.get("failed") for r in fixed["runs"])
    assert _strip(fixed["runs"]) == _strip(clean["runs"])
