"""Every JSON handtrack writes parses strictly: null, never NaN or Infinity."""

from __future__ import annotations

import json
import math

import cv2
import numpy as np
import pytest

from handsim.cli import main


def _strict(text: str):
    def refuse(name):
        raise AssertionError(f"{name} in JSON output")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_numbers_become_null_and_numpy_values_plain_ones():
    from handsim.eval.formats import strict_json

    doc = {"a": math.nan, "b": [math.inf, np.float32(1.5), (np.int64(3), -math.inf)],
           "c": np.array([1.0, np.nan]), "d": {"e": np.float64(np.nan), "f": None}}
    text = strict_json.dumps(doc)
    assert text == ('{"a": null, "b": [null, 1.5, [3, null]], "c": [1.0, null], '
                    '"d": {"e": null, "f": null}}')
    assert strict_json.dumps({"x": 0.1, "y": [1, 2]}, indent=1) == \
        json.dumps({"x": 0.1, "y": [1, 2]}, indent=1)


def test_results_json_is_strict(tmp_path):
    from handsim.eval.bench.runner import write_json

    write_json(tmp_path / "results.json", {"runs": [{"mean_center_error_px": math.inf,
                                                     "precision_20px": math.nan}]})
    data = _strict((tmp_path / "results.json").read_text())
    assert data["runs"][0] == {"mean_center_error_px": None, "precision_20px": None}


def test_score_json_is_strict_for_a_tracker_that_answers_infinity(tmp_path, capsys):
    folder = tmp_path / "frames"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for k in range(6):
        cv2.imwrite(str(folder / f"{k:03d}.png"), rng.integers(0, 255, (48, 64, 3), np.uint8))
    truth = tmp_path / "groundtruth_rect.txt"
    truth.write_text("20,14,16,12\n" * 6)
    # A lost answer at infinity: legal, and a miss.
    assert main(["score", "--video", str(folder), "--truth", str(truth), "--tracker",
                 "user_trackers:Answers", "--params",
                 '{"centroid": [1e999, 1e999], "lost": true}', "--json"]) == 0
    run = _strict(capsys.readouterr().out.strip().splitlines()[-1])
    # 64x48 frames: a diagonal of 80 px on the 5 judged frames after the start.
    assert run["mean_center_error_px"] == pytest.approx(5 * 80 / 6, abs=1e-3)
    assert run["precision_20px"] == pytest.approx(1 / 6, abs=1e-6)
