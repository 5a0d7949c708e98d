"""``handtrack score --results``: a tracker's result file scored on an annotated clip, as the
tracker's own run is; the standard figures beside the paper's."""

from __future__ import annotations

import json

import numpy as np

from handsim.cli import main
from handsim.eval.formats import result_files
from handsim.eval.formats.truth_csv import read_truth
from handsim.eval.scoring import score


def _score(capsys, *argv):
    code = main(["score", *argv, "--json"])
    captured = capsys.readouterr()
    return code, (json.loads(captured.out.strip().splitlines()[-1]) if code == 0 else None), \
        captured.err


def _truth_file(rendered, tmp_path, lost_from=None):
    truth = read_truth(rendered / "a.csv")
    start = score.start_frame(truth.visible)
    boxes = truth.box[start:].copy()
    if lost_from is not None:
        boxes[lost_from:] = np.nan
    path = tmp_path / "mine.txt"
    path.write_text(result_files.box_lines(boxes))
    return path, start


def test_a_file_of_the_true_boxes_tracks_every_frame(rendered, tmp_path, capsys):
    path, _ = _truth_file(rendered, tmp_path)
    code, run, _ = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--results", str(path))
    assert code == 0 and run["tracker"] == "mine"
    assert run["tracked_frames"] == run["judged_frames"]
    assert run["mean_iou"] == 1.0 and run["success_auc"] == 20 / 21  # nothing is above 1
    assert "vot_failures" not in run  # the protocol needs the tracker itself


def test_a_file_that_stops_answering_is_lost_there(rendered, tmp_path, capsys):
    path, start = _truth_file(rendered, tmp_path, lost_from=10)
    code, run, _ = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--results", str(path))
    assert code == 0 and run["lost_at"] == start + 10 and run["tracked_frames"] == 10


def test_a_tracker_scored_on_a_clip_has_the_vot_figures(rendered, capsys):
    code, run, _ = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--tracker", "fof")
    assert code == 0 and run["vot_frames"] == run["judged_frames"]
    assert 0 <= run["vot_failures"] and 0 < run["success_auc"] <= 1


def test_a_file_that_does_not_fit_the_clip_gets_one_line(rendered, tmp_path, capsys):
    path = tmp_path / "short.txt"
    path.write_text("1,2,3,4\n" * 5)
    code, _, err = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--results", str(path))
    assert code == 2 and f"{path} has 5 lines" in err and len(err.strip().splitlines()) == 1
    code, _, err = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--results", str(path), "--tracker", "fof")
    assert code == 2 and "leave out --tracker" in err


def test_a_second_instance_that_cannot_be_made_ends_the_protocol_only(rendered, capsys,
                                                                       monkeypatch):
    import user_trackers

    monkeypatch.setattr(user_trackers.OnlyOnce, "made", 0)
    code, run, _ = _score(capsys, "--video", str(rendered / "frames"), "--truth",
                          str(rendered / "a.csv"), "--tracker", "user_trackers:OnlyOnce")
    assert code == 0 and "only one instance" in run["vot_failed"]
    assert run["vot_failures"] >= 2 and run["tracked_frames"] >= 1
