"""The CI gate: user trackers in the bench, failures recorded, baselines, JUnit reports."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from handsim.cli import main


@pytest.fixture
def suite(tiny_suite):
    return tiny_suite("ab", frames=15)


def _bench(suite, out, trackers, *extra):
    return main(["bench", "--suite", str(suite), "--trackers", trackers, "--out", str(out),
                 *extra])


@pytest.mark.slow  # a user tracker runs in a worker process, whatever --jobs
@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_crashing_user_tracker_is_recorded_and_the_others_are_intact(suite, tmp_path, capsys,
                                                                      jobs):
    assert _bench(suite, tmp_path / "alone", "camshift", "--jobs", "1") == 0
    crash = "user_trackers:Crashes"
    assert _bench(suite, tmp_path / "both", f"camshift,{crash}", "--jobs", jobs) == 0
    err = capsys.readouterr().err
    line = [x for x in err.splitlines() if "failed on" in x]
    assert len(line) == 1 and "RuntimeError: boom second line" in line[0]
    alone = json.loads((tmp_path / "alone" / "results.json").read_text())["runs"]
    both = json.loads((tmp_path / "both" / "results.json").read_text())["runs"]
    strip = [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in alone]
    assert [{k: v for k, v in r.items() if k != "ms_per_frame"} for r in both
            if r["tracker"] == "camshift"] == strip
    crashed = [r for r in both if r["tracker"] == crash]
    assert len(crashed) == 2 and all(r["tracked_frames"] == 0 and r["failed"] for r in crashed)


@pytest.mark.slow  # two benches in workers; test_plugins makes such trackers in-process
def test_a_user_tracker_by_import_path_is_benched_with_its_parameters(suite, tmp_path, capsys):
    path = "user_trackers:HoldStill"
    assert _bench(suite, tmp_path / "r", f"{path},camshift", "--jobs", "1") == 0
    assert f"| {path} |" in capsys.readouterr().out
    assert _bench(suite, tmp_path / "p", path, "--jobs", "1", "--params",
                  json.dumps({path: {"nope": 1}})) == 0
    runs = json.loads((tmp_path / "p" / "results.json").read_text())["runs"]
    assert all("cannot be made with parameters" in r["failed"] for r in runs)


def test_the_gate_passes_on_identical_results_and_fails_on_a_regression(suite, tmp_path, capsys):
    base = tmp_path / "base"
    assert _bench(suite, base, "camshift,fof", "--jobs", "1") == 0
    saved = json.loads((base / "results.json").read_text())
    capsys.readouterr()
    assert _bench(suite, tmp_path / "same", "camshift,fof", "--jobs", "1", "--baseline",
                  str(base / "results.json")) == 0
    assert "no regression" in capsys.readouterr().out
    better = dict(saved)
    better["runs"] = [dict(r, tracked_frames=r["tracked_frames"] + 5)
                      if r["tracker"] == "fof" else r for r in saved["runs"]]
    (tmp_path / "better.json").write_text(json.dumps(better))
    code = _bench(suite, tmp_path / "worse", "camshift,fof,htfoa", "--jobs", "1", "--baseline",
                  str(tmp_path / "better.json"), "--junit", str(tmp_path / "worse" / "r.xml"))
    out = capsys.readouterr().out
    assert code == 1
    assert "| fof | total |" in out and "REGRESSION" in out
    assert "trackers only now: htfoa" in out
    # within a tolerance of 10 frames per type (5 per sequence), the same drop passes
    assert _bench(suite, tmp_path / "tolerated", "camshift,fof", "--jobs", "1", "--baseline",
                  str(tmp_path / "better.json"), "--tolerance", "10") == 0
    suite_xml = ET.parse(tmp_path / "worse" / "r.xml").getroot()  # inside a new --out, as CI
    assert suite_xml.tag == "testsuite" and suite_xml.get("tests") == "6"
    cases = suite_xml.findall("testcase")
    assert {c.get("classname") for c in cases} == {"handtrack.camshift", "handtrack.fof",
                                                   "handtrack.htfoa"}
    failed = [c for c in cases if c.find("failure") is not None]
    assert {c.get("classname") for c in failed} == {"handtrack.fof"}
    assert suite_xml.get("failures") == str(len(failed))
    assert all(c.get("name").endswith(("seed 3", "seed 4")) for c in cases)


@pytest.mark.slow
def test_opencv_mil_scores_the_same_whatever_the_jobs(suite, tmp_path):
    for jobs in ("1", "2"):
        assert _bench(suite, tmp_path / jobs, "opencv-mil,camshift", "--jobs", jobs) == 0
    one, two = (json.loads((tmp_path / j / "results.json").read_text()) for j in ("1", "2"))
    assert one["by_type"] == two["by_type"]
    assert [r["precision_curve"] for r in one["runs"]] == [r["precision_curve"]
                                                           for r in two["runs"]]
