"""``handtrack export``: a suite written as OTB, GOT-10k and VOT datasets that the toolkits read,
the boxes being the environment's from the bench's start frame, the same bytes whatever the
number of processes, other folders refused, an interrupted export resumed."""

from __future__ import annotations

import os
from pathlib import Path

import cv2
import numpy as np
import pytest
import tomli_w

from handsim.cli import main
from handsim.env import HandTrackingEnv
from handsim.errors import HandsimError
from handsim.eval.datasets import export as ex
from handsim.eval.datasets.layouts import cover_levels
from handsim.eval.formats.clip_writer import rollout
from handsim.eval.formats.truth_csv import read_truth
from handsim.world.scenario import load_scenario

EDGE_FRAMES = 30


def _edge_path() -> list[list[int]]:
    """The wrist below the frame (only fingertips seen), rising until the hand is whole (frame
    9), held, then leaving by the right border (partly seen, then absent from frame 27)."""
    path = []
    for k in range(EDGE_FRAMES):
        y = 760 if k < 4 else max(360, 760 - (k - 3) * 50)
        x = 300 if k < 20 else 300 + (k - 19) * 90
        path.append([x, y])
    return path


EDGE = {"frames": EDGE_FRAMES, "person": "wei", "scene": {"hand_length_px": 180.0},
        "motion": {"kind": "replay", "path": _edge_path(), "roll_deg": [90.0] * EDGE_FRAMES}}
TINY = 'frames = 20\nseed = 3\nperson = "mei"\n[motion]\nspeed = "quick"\n'
IDS = ["a-s3", "edge-s0"]


@pytest.fixture(scope="module")
def suite(tmp_path_factory) -> Path:
    """A folder suite: a tiny quick scenario, and the hand entering and leaving the frame."""
    folder = tmp_path_factory.mktemp("suite")
    (folder / "a.toml").write_text(TINY)
    (folder / "edge.toml").write_text(tomli_w.dumps(EDGE))
    return folder




@pytest.fixture(scope="module")
def edge_truth(suite):
    """The environment's frames, boxes and visible fractions of the edge scenario, and its
    start frame (the first with the hand fully visible)."""
    env = HandTrackingEnv(load_scenario(suite / "edge.toml"))
    frames, boxes, visible = [], [], []
    for _, obs, info in rollout(env, 0):
        frames.append(obs)
        boxes.append(info["hand_bbox"])
        visible.append(info["hand_visible_fraction"])
    visible = np.array(visible)
    start = int(np.argmax(visible >= 1.0))
    assert 0 < start and (visible[start:] == 0).any() and ((0 < visible) & (visible < 1)).any()
    return np.array(frames)[start:], np.array(boxes)[start:], visible[start:], start


def _export(suite, fmt, out, **kwargs) -> dict:
    jobs = kwargs.pop("jobs", 1)
    return ex.run(ex.plan(str(suite), fmt, out, **kwargs), jobs)


def _tree(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file()}


def test_got10k_toolkit_loads_the_export_with_the_envs_boxes(suite, edge_truth, tmp_path):
    from got10k.datasets import GOT10k
    from got10k.experiments import ExperimentGOT10k

    _, boxes, visible, start = edge_truth
    out = tmp_path / "got10k"
    done = _export(suite, "got10k", out)
    assert done["sequences"] == 2 and done["frames"] == 20 + EDGE_FRAMES - start
    data = GOT10k(str(out), subset="val", return_meta=True)
    assert data.seq_names == IDS
    for name in IDS:
        img_files, anno, meta = data[name]
        assert len(img_files) == len(anno) == len(meta["cover"]) == len(meta["absence"])
        assert meta["resolution"] == "(640, 480)"
    img_files, anno, meta = data["edge-s0"]
    gone = visible == 0
    assert np.array_equal(anno[~gone], boxes[~gone]) and not anno[gone].any()
    assert np.array_equal(meta["absence"], gone) and np.array_equal(meta["cover"],
                                                                    cover_levels(visible))
    assert meta["first_frame"] == str(start) and meta["scenario"] == "edge"
    # Its evaluation runs on the export: the truth as a tracker's boxes overlaps it wholly.
    results = tmp_path / "results"
    for name in IDS:
        folder = results / "GOT-10k" / "truth" / name
        folder.mkdir(parents=True)
        anno = data[name][1]
        np.savetxt(folder / f"{name}_001.txt", anno, fmt="%.4f", delimiter=",")
        np.savetxt(folder / f"{name}_time.txt", np.full(len(anno), 0.01), fmt="%.4f")
    perf = ExperimentGOT10k(str(out), subset="val", result_dir=str(results),
                            report_dir=str(tmp_path / "reports")).report(["truth"])
    assert perf["truth"]["overall"]["ao"] == pytest.approx(1.0)
    assert perf["truth"]["seq_wise"]["edge-s0"]["length"] == EDGE_FRAMES - start - 1


def test_otb_png_frames_and_truth_read_back_exactly(suite, edge_truth, tmp_path):
    frames, boxes, visible, _ = edge_truth
    out = tmp_path / "otb"
    _export(suite, "otb", out, image="png")
    assert sorted(p.name for p in out.iterdir()) == [*IDS, ex.MANIFEST]
    seq = out / "edge-s0"
    truth = read_truth(seq / "groundtruth_rect.txt")
    gone = visible == 0
    assert np.array_equal(truth.box[~gone], boxes[~gone]) and np.isnan(truth.box[gone]).all()
    images = sorted((seq / "img").glob("*.png"))
    assert [p.name for p in images[:2]] == ["0001.png", "0002.png"]
    assert len(images) == len(truth) == len(frames)
    for k in (0, len(frames) - 1):
        assert np.array_equal(cv2.imread(str(images[k]))[..., ::-1], frames[k])


def test_vot_layout_lists_its_sequences_and_marks_absent_frames(suite, edge_truth, tmp_path):
    frames, _, visible, _ = edge_truth
    out = tmp_path / "vot"
    _export(suite, "vot", out)
    assert (out / "list.txt").read_text().split() == IDS
    seq = out / "edge-s0"
    props = dict(line.split("=", 1) for line in (seq / "sequence").read_text().splitlines())
    assert props["channels.color"] == "color/%08d.jpg" and props["name"] == "edge-s0"
    rows = (seq / "groundtruth.txt").read_text().splitlines()
    assert len(rows) == len(list((seq / "color").glob("*.jpg"))) == len(frames)
    assert [r == "0" for r in rows] == (visible == 0).tolist()
    # JPEG frames: the environment's RGB frame, its channels in OpenCV's order on disk.
    first = cv2.imread(str(seq / "color" / "00000001.jpg"))[..., ::-1].astype(float)
    error = np.abs(first - frames[0]).mean()
    assert error < 3.0 < np.abs(first[..., ::-1] - frames[0]).mean()


@pytest.mark.slow  # a spawn pool: its start alone takes seconds
def test_jobs_1_and_2_write_the_same_bytes(suite, tmp_path):
    done = _export(suite, "vot", tmp_path / "one", jobs=1)
    _export(suite, "vot", tmp_path / "two", jobs=2)
    one, two = _tree(tmp_path / "one"), _tree(tmp_path / "two")
    # Every frame, two files a sequence, the list and the manifest.
    assert one == two and len(one) == done["frames"] + 2 * len(IDS) + 2


def test_a_folder_holding_anything_else_is_refused(suite, tmp_path):
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "notes.txt").write_text("mine")
    with pytest.raises(HandsimError, match="already holds files"):
        ex.plan(str(suite), "vot", stray)
    out = tmp_path / "out"
    _export(suite, "otb", out)
    with pytest.raises(HandsimError, match="another export .format 'otb', not 'vot'"):
        ex.plan(str(suite), "vot", out)
    with pytest.raises(HandsimError, match="another export .seeds 1, not 2"):
        ex.plan(str(suite), "otb", out, seeds=2)
    before = _tree(out)
    _export(suite, "otb", out)  # this very run again: allowed, the same files
    assert _tree(out) == before
    (out / "extra").mkdir()
    with pytest.raises(HandsimError, match="holds extra, which this export does not write"):
        ex.plan(str(suite), "otb", out)
    with pytest.raises(HandsimError, match="GOT-10k's frames are jpg"):
        ex.plan(str(suite), "got10k", tmp_path / "new", image="png")


def test_an_interrupted_export_resumes_to_the_same_files(suite, tmp_path, monkeypatch):
    whole = tmp_path / "whole"
    _export(suite, "vot", whole)
    out = tmp_path / "out"

    def stop(frames):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):  # after the first (longest) sequence
        ex.run(ex.plan(str(suite), "vot", out), 1, progress=stop)
    assert sorted(p.name for p in out.iterdir()) == ["edge-s0", ex.MANIFEST]
    kept = (out / "edge-s0" / "groundtruth.txt").stat()
    # Interrupted inside a sequence: its hidden folder goes; a killed worker's stays behind.
    calls = []

    def flaky(path, rgb, image):
        calls.append(path)
        if len(calls) == 5:
            raise KeyboardInterrupt
        real(path, rgb, image)

    real = ex.write_frame
    monkeypatch.setattr(ex, "write_frame", flaky)
    with pytest.raises(KeyboardInterrupt):
        ex.run(ex.plan(str(suite), "vot", out, resume=True), 1)
    assert sorted(p.name for p in out.iterdir()) == ["edge-s0", ex.MANIFEST]
    monkeypatch.setattr(ex, "write_frame", real)
    (out / ".a-s3.partial-999999").mkdir()
    p = ex.plan(str(suite), "vot", out, resume=True)
    assert p.done == {"edge-s0"}
    done = ex.run(p, 1)
    assert _tree(out) == _tree(whole) and done["frames"] == sum(
        1 for _ in whole.rglob("*.jpg"))
    again = (out / "edge-s0" / "groundtruth.txt").stat()
    assert (again.st_ino, again.st_mtime_ns) == (kept.st_ino, kept.st_mtime_ns)


def test_a_hand_never_fully_visible_is_one_line(tmp_path):
    hidden = {**EDGE, "frames": 6, "motion": {"kind": "replay", "path": [[300, 760]] * 6}}
    folder = tmp_path / "suite"
    folder.mkdir()
    (folder / "low.toml").write_text(tomli_w.dumps(hidden))
    with pytest.raises(HandsimError, match="low: the hand is never fully visible"):
        _export(folder, "otb", tmp_path / "out")
    assert os.listdir(tmp_path / "out") == [ex.MANIFEST]


@pytest.mark.slow
def test_the_command_exports_and_score_reads_the_otb_sequence(suite, tmp_path, capsys):
    out = tmp_path / "otb"
    assert main(["export", "--suite", str(suite), "--format", "otb", "--out", str(out),
                 "--jobs", "1"]) == 0
    said = capsys.readouterr().out.strip().splitlines()[-1]
    assert said.startswith(f"wrote 2 sequences, {sum(1 for _ in out.rglob('*.jpg'))} frames, "
                           f"as OTB in {out}; load with ")
    seq = out / "edge-s0"
    assert main(["score", "--video", str(seq / "img"), "--truth",
                 str(seq / "groundtruth_rect.txt"), "--tracker", "camshift", "--json"]) == 0
    capsys.readouterr()
    for argv, line in ((["--out", str(suite / "inside")], "would overwrite the input --suite"),
                       (["--out", str(out), "--image", "png"], "holds another export")):
        assert main(["export", "--suite", str(suite), "--format", "otb", *argv]) == 2
        err = capsys.readouterr().err
        assert line in err and len(err.strip().splitlines()) == 1


def test_got10ks_evaluation_of_a_benchs_boxes_agrees_with_the_bench(suite, tmp_path):
    """The bench's result files, scored by GOT-10k's own toolkit on the export, give the
    bench's average overlap and success curve (hand leaving the frame included)."""
    from got10k.experiments import ExperimentGOT10k

    from handsim.eval.bench.runner import bench

    out = tmp_path / "got10k"
    _export(suite, "got10k", out)
    trackers = ["fof", "camshift", "user_trackers:HoldStill"]
    res = bench(str(suite), trackers, jobs=1, out=tmp_path / "run")
    results = tmp_path / "results" / "GOT-10k"
    for t in trackers:
        folder = t.replace(":", ".")
        for name in IDS:
            mine = results / folder / name
            mine.mkdir(parents=True)
            for ours, theirs in ((f"{name}.txt", f"{name}_001.txt"),
                                 (f"{name}_time.txt", f"{name}_time.txt")):
                (mine / theirs).write_bytes((tmp_path / "run" / "boxes" / folder /
                                             ours).read_bytes())
    experiment = ExperimentGOT10k(str(out), subset="val", result_dir=str(tmp_path / "results"),
                                  report_dir=str(tmp_path / "reports"))
    for t in trackers:
        theirs = experiment.report([t.replace(":", ".")])[t.replace(":", ".")]["overall"]
        ours = res["standard"][t]
        assert ours["mean_iou"] == pytest.approx(theirs["ao"], abs=1e-6), t
        # GOT-10k's curve has 101 thresholds; OTB's 21 are every fifth of them.
        curve = np.asarray(theirs["succ_curve"])[::5]
        assert np.allclose(ours["success_curve"], curve, atol=1e-6, rtol=0), t
        assert ours["success_auc"] == pytest.approx(float(curve.mean()), abs=1e-6), t
    assert 0 < res["standard"]["user_trackers:HoldStill"]["mean_iou"] < \
        res["standard"]["fof"]["mean_iou"]
