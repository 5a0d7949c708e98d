"""``handtrack validate`` end to end on a tiny clip with a stand-in twin: what it prints and
writes, the real side scored as ``handtrack score`` scores it, the twin's as specified, resume,
force, the baseline gate, and its one-line mistakes."""

from __future__ import annotations

import contextlib
import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import FRAMES, stand_in_twin, write_clip

import tracker
from handsim.cli import main
from handsim.eval.scoring import score
from handsim.eval.scoring.clip_score import score_clip

TRACKERS = "camshift,fof"


def _args(real: Path, out: Path, *extra: str) -> list[str]:
    return ["validate", "--real", str(real), "--out", str(out), "--trackers", TRACKERS, *extra]


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """One run on ``real/blob.mp4``: (real folder, out folder, stdout, clips twins were made
    for)."""
    from handsim.eval.twin import make

    root = tmp_path_factory.mktemp("validate")
    write_clip(root / "real")
    calls: list[str] = []

    def fake(clip, plate_frames=None, plate_dir=None):
        calls.append(clip.name)
        return stand_in_twin(clip, plate_frames, plate_dir)

    buf = io.StringIO()
    with pytest.MonkeyPatch.context() as mp, contextlib.redirect_stdout(buf):
        mp.setattr(make, "make_twin", fake)
        assert main(_args(root / "real", root / "out", "--json")) == 0
    return root / "real", root / "out", buf.getvalue(), calls


def _copy(done, tmp_path) -> Path:
    out = tmp_path / "out"
    shutil.copytree(done[1], out)
    return out


def test_it_prints_the_table_and_ends_with_the_json_line(done):
    real, out, stdout, calls = done
    line = json.loads(stdout.strip().splitlines()[-1])
    assert set(line) == {"reproduced", "spurious", "tau", "replay_error_hw", "pairs"}
    assert [(p["clip"], p["tracker"]) for p in line["pairs"]] == [("blob", "camshift"),
                                                                 ("blob", "fof")]
    assert "| blob | camshift |" in stdout and "reproduced " in stdout
    assert calls == ["blob"]
    doc = json.loads((out / "validate.json").read_text())
    assert doc["pairs"] == line["pairs"] and doc["reproduced"] == line["reproduced"]
    for name in ("validate.png", "plots/camshift.png", "plots/fof.png", "clips/blob.json",
                 "twins/blob.toml", "strips/blob/clip.jpg"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "report.html").read_text().count("data:image/") >= 4


@pytest.mark.parametrize("name", TRACKERS.split(","))
def test_the_real_side_is_scored_as_handtrack_score_scores_it(done, name):
    real, _, stdout, _ = done
    p = next(p for p in json.loads(stdout.splitlines()[-1])["pairs"] if p["tracker"] == name)
    run = score_clip(str(real / "blob.mp4"), real / "blob.truth.csv", name)
    assert (p["real_tracked"], p["real_lost_at"]) == (run["tracked_frames"], run["lost_at"])
    assert p["real_on_hand"] == pytest.approx(run["on_hand_fraction"])


def test_the_twin_starts_from_its_keypoint_box_and_is_judged_on_the_real_frames(done):
    """CamShift rerun here on the twin's own file: from its keypoint box at the real start,
    on target inside each frame's keypoint box, on the frames the real truth judges."""
    from handsim.env import HandTrackingEnv
    from handsim.eval.formats.clip_writer import rollout
    from handsim.eval.formats.truth_csv import read_truth
    from handsim.eval.validate.lockstep import start_box
    from handsim.world.scenario import load_scenario

    real, out, stdout, _ = done
    truth = read_truth(real / "blob.truth.csv")
    judged = score.judged_frames(truth.visible, truth.centroid)
    start = score.start_frame(truth.visible)
    env = HandTrackingEnv(load_scenario(out / "twins" / "blob.toml"))
    t = tracker.make("camshift")
    hits, errors = np.zeros(FRAMES, bool), []
    for k, obs, info in rollout(env, env.scenario.seed):
        kp = info["hand_keypoints"]
        (x0, y0), (x1, y1) = kp.min(0), kp.max(0)
        if k == start:
            t.init(obs, start_box(np.array([x0, y0, x1 - x0, y1 - y0]), (640, 480), "twin"))
        elif k > start:
            r = t.update(obs)
            hits[k] = not r.lost and x0 <= r.centroid[0] < x1 and y0 <= r.centroid[1] < y1
        if judged[k]:
            errors.append(np.hypot(*(kp.mean(0) - truth.centroid[k])) / truth.box[k, 2])
    hits[start] = True
    p = next(p for p in json.loads(stdout.splitlines()[-1])["pairs"] if p["tracker"] ==
             "camshift")
    assert p["twin_tracked"] == score.tracking_length(hits, start, judged)
    assert p["twin_lost_at"] == score.first_loss(hits, judged, start)
    assert json.loads(stdout.splitlines()[-1])["replay_error_hw"] == pytest.approx(
        float(np.median(errors)), abs=1e-4)


@pytest.mark.slow
def test_resume_keeps_the_clips_done_and_runs_only_the_new_ones(done, tmp_path, twin_calls,
                                                                capsys):
    real, _, stdout, _ = done
    out = _copy(done, tmp_path)
    assert main(_args(real, out, "--resume", "--json")) == 0
    assert twin_calls == []
    assert capsys.readouterr().out.splitlines()[-1] == stdout.splitlines()[-1]
    more = tmp_path / "more"
    shutil.copytree(real, more)
    write_clip(more / "sub", "second")
    out2 = tmp_path / "out2"
    assert main(_args(more, out2, "--json")) == 0
    twin_calls.clear()
    (out2 / "clips" / "sub" / "second.json").unlink()
    assert main(_args(more, out2, "--resume", "--json")) == 0
    assert twin_calls == ["second"]
    pairs = json.loads(capsys.readouterr().out.splitlines()[-1])["pairs"]
    assert [p["clip"] for p in pairs] == ["blob", "blob", "sub/second", "sub/second"]


@pytest.mark.slow
def test_a_folder_with_results_is_refused_and_replaced_with_force(done, tmp_path, twin_calls,
                                                                  capsys):
    real = done[0]
    out = _copy(done, tmp_path)
    assert main(_args(real, out)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "holds the results of a validate run; use --resume" in err[0]
    assert main(_args(real, out, "--resume", "--trackers", "camshift")) == 2
    assert "holds another run (trackers" in capsys.readouterr().err
    assert main(_args(real, out, "--force", "--json")) == 0
    assert twin_calls == ["blob"]
    assert capsys.readouterr().out.splitlines()[-1] == done[2].splitlines()[-1]


def test_the_baseline_gate_exits_1_when_reproduced_or_tau_drops(done, tmp_path, capsys):
    real, _, stdout, _ = done
    out = _copy(done, tmp_path)
    own = tmp_path / "own.json"
    shutil.copy(out / "validate.json", own)
    assert main(_args(real, out, "--resume", "--baseline", str(own))) == 0
    assert "no drop" in capsys.readouterr().out
    better = json.loads(own.read_text())
    # Every loss reproduced at its frame, the totals far apart and in one order.
    better["pairs"] = [{**p, "real_lost_at": 5, "twin_lost_at": 5, "real_tracked": 100 * i,
                        "twin_tracked": 100 * i} for i, p in enumerate(better["pairs"], 1)]
    (tmp_path / "better.json").write_text(json.dumps(better))
    now = json.loads(stdout.splitlines()[-1])
    assert (now["reproduced"], now["tau"]) != (1.0, 1.0)  # this clip's twin is imperfect
    assert main(_args(real, out, "--resume", "--baseline", str(tmp_path / "better.json"))) == 1
    assert "DROPPED" in capsys.readouterr().out


def _one_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("handtrack: error: "), err
    return err[0]


@pytest.mark.parametrize("make, extra, says", [
    (lambda d: write_clip(d, rows=FRAMES - 1), (), "has 39 rows but"),
    (lambda d: ((d / "bad.mp4").write_bytes(b"not a video"),
                (d / "bad.truth.csv").write_text("frame,cx,cy,x,y,w,h,visible\n0,1,1,0,0,2,2,1\n")),
     (), "bad.mp4"),
    (lambda d: write_clip(d), ("--plate-frames", "blob=0:3"), "hold a hand"),
    (lambda d: write_clip(d), ("--plate-frames", "other=0:3"), "names clip 'other'"),
    (lambda d: None, (), "holds no clip with a truth file"),
    (lambda d: write_clip(d), ("--trackers", "nope"), "unknown tracker 'nope'"),
    (lambda d: write_clip(d), ("--resume", "--force"), "give one"),
])
def test_mistakes_are_one_line_and_exit_2(make, extra, says, tmp_path, twin_calls, capsys):
    real = tmp_path / "real"
    real.mkdir()
    make(real)
    assert main(_args(real, tmp_path / "out", *extra)) == 2  # a later --trackers wins
    assert says in _one_line(capsys)
    assert twin_calls == []


def test_an_out_folder_inside_the_real_folder_is_refused(tmp_path, capsys):
    write_clip(tmp_path / "real")
    assert main(_args(tmp_path / "real", tmp_path / "real" / "out")) == 2
    assert "would overwrite the input --real" in _one_line(capsys)


@pytest.mark.parametrize("damage, says", [
    (lambda out: (out / "clips" / "blob.json").write_text("{"), "is not a usable validate "
     "result (not JSON)"),
    (lambda out: (out / "clips" / "blob.json").write_text('{"schema_version": 1, "identity": '
                                                          '{}}'), "holds another run"),
])
def test_a_broken_saved_clip_is_refused_on_resume_in_one_line(damage, says, done, tmp_path,
                                                              capsys):
    out = _copy(done, tmp_path)
    damage(out)
    assert main(_args(done[0], out, "--resume")) == 2
    assert says in _one_line(capsys)


def test_a_baseline_that_is_not_a_validate_result_is_one_line(done, tmp_path, capsys):
    (tmp_path / "base.json").write_text('{"schema_version": 1, "pairs": [{"clip": "x"}]}')
    assert main(_args(done[0], tmp_path / "out", "--baseline", str(tmp_path / "base.json"))) == 2
    assert "pairs[0].tracker is None" in _one_line(capsys)


def test_a_baseline_that_this_run_would_rewrite_is_refused(tmp_path, capsys):
    write_clip(tmp_path / "real")
    out = tmp_path / "out"
    assert main(_args(tmp_path / "real", out, "--baseline", str(out / "validate.json"))) == 2
    assert "is the validate.json this run writes; copy it out of --out first" in _one_line(capsys)
