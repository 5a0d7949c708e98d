"""Users' trackers in the bench's lockstep: what one draws is its own, a bad answer is a failed
run naming it, and a run without answers scores as one."""

from __future__ import annotations

import math

import numpy as np
import pytest

from handsim.eval.bench import report, tables
from handsim.eval.scoring.sequence import run_sequence
from tracker.api import ProtocolError, TrackResult


def _same_but_time(a: dict, b: dict) -> bool:
    return {k: v for k, v in a.items() if k != "ms_per_frame"} == \
        {k: v for k, v in b.items() if k != "ms_per_frame"}


@pytest.mark.parametrize("drawer", ["user_trackers:Drawer", "user_trackers:DrawerSubclass"])
def test_what_a_tracker_draws_into_its_frame_changes_no_other_score(short, drawer):
    s = short(frames=60)
    alone = run_sequence(s, ["htfoa"])[0]
    after = next(r for r in run_sequence(s, [drawer, "htfoa"]) if r["tracker"] == "htfoa")
    before = next(r for r in run_sequence(s, ["htfoa", drawer]) if r["tracker"] == "htfoa")
    assert _same_but_time(after, before) and _same_but_time(after, alone)


@pytest.mark.parametrize("fields, message", [
    ({"centroid": (math.nan, 100.0)}, "must be finite unless lost"),
    ({"centroid": (math.inf, 100.0)}, "must be finite unless lost"),
    ({"centroid": (1.0, 2.0, 3.0)}, "centroid must be two numbers"),
    ({"lost": "no"}, "lost must be True or False, got 'no'"),
    ({"points": np.zeros((4, 3), np.float32)}, "points must be a numeric array of shape"),
])
def test_a_bad_answer_is_a_failed_run_naming_the_tracker(short, fields, message):
    name = "user_trackers:Answers"
    runs = {r["tracker"]: r for r in run_sequence(short(frames=30), [name, "htfoa"],
                                                    {name: fields})}
    bad = runs[name]
    assert bad["failed"].startswith(f"tracker {name}: ") and message in bad["failed"]
    assert bad["lost_at"] == bad["start"] + 1 and bad["lost_cause"] == "failed"
    assert "failed" not in runs["htfoa"] and runs["htfoa"]["tracked_frames"] > 1


def test_a_built_in_trackers_bad_answer_is_a_bug_and_raises(short, monkeypatch):
    from tracker.htfoa import HTFOA

    def nan_centroid(self, frame):
        return TrackResult((math.nan, 0.0), (0.0, 0.0, 4.0, 4.0), np.zeros((0, 2), np.float32),
                           np.zeros(0, np.int8), False)

    monkeypatch.setattr(HTFOA, "_update", nan_centroid)
    with pytest.raises(ProtocolError, match="tracker htfoa: .*must be finite"):
        run_sequence(short(frames=20), ["htfoa"])


def test_a_tracker_that_never_answers_has_no_precision(short):
    r = run_sequence(short(frames=30), ["user_trackers:NeverAnswers"])[0]
    # Only the start frame (the true box) is within 20 px; every other judged frame is a miss.
    assert r["precision_20px"] == pytest.approx(1 / r["judged_frames"], abs=1e-6)
    assert r["mean_center_error_px"] > 700 and r["tracked_frames"] == 1


def test_a_failed_run_scores_zero_everywhere_and_the_report_says_so(short):
    runs = run_sequence(short(frames=30), ["user_trackers:Crashes"])
    r = runs[0]
    assert r["failed"] and r["tracked_frames"] == 0
    assert r["on_hand_fraction"] == 0 and r["precision_20px"] == 0
    assert set(r["precision_curve"]) == {0} and r["mean_center_error_px"] == pytest.approx(800)
    assert all(c["on_hand_fraction"] == 0 and c["tracked_frames"] == 0
               for c in r["criteria"].values())
    curve, p20, err = tables.pooled_precision(runs)
    assert p20 == 0 and not curve.any() and err == pytest.approx(800)
    results = {"trackers": ["user_trackers:Crashes"], "runs": runs}
    page = report.precision(results)
    assert "<td>0.000</td><td>800.0</td><td>0.0 %</td>" in page


@pytest.mark.slow
def test_the_bench_scores_a_tracker_alike_whatever_its_company_and_order(tmp_path):
    import json
    from pathlib import Path

    from handsim.cli import main

    shipped = Path(__file__).parents[4] / "scenarios" / "quick" / "001.toml"
    suite = tmp_path / "suite"
    suite.mkdir()
    (suite / "a.toml").write_text(shipped.read_text().replace("frames = 300", "frames = 60"))
    got = []
    for order in ("user_trackers:Drawer,htfoa", "htfoa,user_trackers:Drawer"):
        out = tmp_path / order.replace(":", "_").replace(",", "-")
        assert main(["bench", "--suite", str(suite), "--trackers", order, "--out", str(out),
                     "--jobs", "1"]) == 0
        runs = json.loads((out / "results.json").read_text())["runs"]
        got.append(next(r for r in runs if r["tracker"] == "htfoa"))
    assert _same_but_time(*got)
