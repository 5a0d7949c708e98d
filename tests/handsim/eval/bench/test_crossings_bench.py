"""The bench's crossings of the hands: in results.json, the printed tables and the report, only
where the suite's hands cross."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from handsim.cli import main
from handsim.errors import HandsimError
from handsim.eval.bench import report, results, tables
from handsim.eval.bench.runner import assemble

SEQUENCES = [{"name": "a", "type": "000", "frames": 40, "seeds": [3]},
             {"name": "b", "type": "100", "frames": 40, "seeds": [4]}]


def _run(sequence, tracker, tracked=40, **more):
    return {"sequence": sequence, "seed": 3 if sequence == "a" else 4,
            "type": "000" if sequence == "a" else "100", "tracker": tracker, "frames": 40,
            "start": 0, "tracked_frames": tracked, "judged_frames": 40,
            "on_hand_fraction": tracked / 40, "precision_20px": 1.0,
            "precision_curve": [1.0] * 26, "mean_center_error_px": 3.0, "ms_per_frame": 1.0,
            "success_curve": [0.5] * 21, "success_auc": 0.5, "mean_iou": 0.5,
            "success_frames": 39, "lost_at": None if tracked == 40 else tracked,
            "lost_cause": None, **more}


def _results(runs):
    return assemble("mine", ["guided", "camshift"], SEQUENCES, runs)


def _crossed(a=(2, 2, 1), b=(3, 1, 0), c=(2, 2, 2), d=(3, 0, 0)):
    keys = ("crossings", "crossings_met", "crossings_held")
    return _results([_run("a", "guided", **dict(zip(keys, a, strict=True))),
                     _run("b", "guided", **dict(zip(keys, b, strict=True))),
                     _run("a", "camshift", 9, **dict(zip(keys, c, strict=True))),
                     _run("b", "camshift", 5, **dict(zip(keys, d, strict=True)))])


def test_the_crossing_table_sums_each_trackers_runs():
    table = tables.crossing_table(_crossed())
    assert "| guided | 5 | 3 | 1 | 33.3 % |" in table
    assert "| camshift | 5 | 2 | 2 | 100.0 % |" in table
    assert "10 frames later" in table
    printed = tables.table2(_crossed())
    assert printed.endswith(table) and tables.table2(_crossed(), crossings=False) in printed
    assert tables.parse_table2(printed) == _crossed()["by_type"]


def test_a_tracker_that_met_no_crossing_has_no_share():
    table = tables.crossing_table(_crossed(a=(2, 0, 0), b=(3, 0, 0)))
    assert "| guided | 5 | 0 | 0 | - |" in table


def test_a_suite_without_crossings_prints_and_reports_as_before(tmp_path):
    plain = _results([_run(s, t) for s in "ab" for t in ("guided", "camshift")])
    assert tables.crossing_table(plain) == ""
    assert tables.table2(plain) == tables.table2(plain, crossings=False)
    assert "Crossings" not in tables.table2(plain) and report.crossings(plain) == []
    assert "crossings" not in report.bench_page(plain, tmp_path).lower()
    assert "Crossings of the hands" in report.bench_page(_crossed(), tmp_path)


@pytest.mark.parametrize("change, message", [
    ({"crossings_held": 3}, "impossible crossing counts: 2 crossings, 2 met, 3 held"),
    ({"crossings_met": 3}, "impossible crossing counts: 2 crossings, 3 met, 1 held"),
    ({"crossings_met": None}, "not three whole numbers"),
    ({"crossings": 2.0}, "not three whole numbers"),
    ({"crossings_held": True}, "not three whole numbers"),
])
def test_impossible_crossing_counts_are_refused_on_resume(tmp_path, change, message):
    doc = _crossed()
    doc["runs"][0].update(change)
    with pytest.raises(HandsimError, match=message):
        results.validate(tmp_path / "results.json", doc)
    assert len(results.validate(tmp_path / "results.json", _crossed())) == 4


def test_the_bench_shows_the_crossings_of_its_suite(tiny_suite, crossing_env, tmp_path):
    crossing_env(over=range(12, 17))  # one crossing in each sequence: onset 12, judged at 22
    out, suite = tmp_path / "out", str(tiny_suite("a", frames=40))
    args = ["bench", "--suite", suite, "--trackers", "guided,htfoa", "--jobs", "1", "--out",
            str(out)]
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        assert main(args) == 0
    printed = text.getvalue()
    saved = json.loads((out / "results.json").read_text())
    runs = {r["tracker"]: r for r in saved["runs"]}
    assert {t: (r["crossings"], r["crossings_met"]) for t, r in runs.items()} == \
        {"guided": (1, 1), "htfoa": (1, 1)}
    for t, r in runs.items():
        held = r["crossings_held"]
        assert f"| {t} | 1 | 1 | {held} | {100 * held:.1f} % |" in printed
    assert tables.parse_table2(printed) == saved["by_type"]
    page = (out / "report.html").read_text()
    assert "<h2 id='crossings'>Crossings of the hands</h2>" in page
    assert page.count("<th>met on the target</th>") == 1  # its own section, not in Table 2
    assert main([*args, "--resume"]) == 0  # the saved counts pass the resume's checks
    assert json.loads((out / "results.json").read_text())["runs"] == saved["runs"]
