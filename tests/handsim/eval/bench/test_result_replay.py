"""``bench --results``: result files scored exactly as the run that wrote them, every built-in
tracker's; VOT's reset protocol written and read; files that do not fit refused in one line."""

from __future__ import annotations

import json
import shutil

import pytest

import tracker
from handsim.cli import main
from handsim.eval.bench.runner import bench
from handsim.eval.formats.sequence_ids import sequence_id


@pytest.fixture(scope="module")
def benched(tmp_path_factory):
    """Every built-in tracker and a user's that drifts off the hand, on a short suite."""
    root = tmp_path_factory.mktemp("replay")
    suite = root / "suite"
    suite.mkdir()
    (suite / "a.toml").write_text('frames = 30\nseed = 3\nperson = "wei"\n')
    (suite / "b.toml").write_text('frames = 30\nseed = 4\nperson = "mei"\n[motion]\n'
                                  'speed = "quick"\n')
    trackers = [*tracker.names(), "user_trackers:Drifts"]
    res = bench(str(suite), trackers, jobs=1, out=root / "run", seeds=2)
    return root, suite, trackers, res


def _figures(run):
    return {k: v for k, v in run.items() if k != "tracker"}


def test_every_trackers_result_files_score_as_its_run(benched, tmp_path):
    root, suite, trackers, res = benched
    copies = {}
    for t in trackers:  # outside the bench's --out, named after the tracker as the bench ran it
        copies[t] = shutil.copytree(root / "run" / "boxes" / t.replace(":", "."),
                                    tmp_path / "files" / f"{t.replace(':', '.')}-file")
    again = bench(str(suite), [], jobs=1, out=tmp_path / "again", seeds=2,
                  replays={folder.name: folder for folder in copies.values()})
    assert len(again["runs"]) == len(res["runs"])
    by = {(r["sequence"], r["seed"], r["tracker"]): r for r in again["runs"]}
    for r in res["runs"]:
        name = f"{r['tracker'].replace(':', '.')}-file"
        assert _figures(by[(r["sequence"], r["seed"], name)]) == _figures(r), r["tracker"]
    for t in trackers:
        name = f"{t.replace(':', '.')}-file"
        assert again["by_type"][name] == res["by_type"][t]
        assert again["intervals"][name] == res["intervals"][t]
        assert again["standard"][name] == res["standard"][t]


def test_a_tracker_that_drifts_off_fails_and_is_started_again(benched):
    root, _, _, res = benched
    runs = [r for r in res["runs"] if r["tracker"] == "user_trackers:Drifts"]
    assert sum(r["vot_failures"] for r in runs) >= 1
    seq = next(r for r in runs if r["vot_failures"])
    lines = (root / "run" / "boxes" / "user_trackers.Drifts" / "baseline" /
             (s := sequence_id(seq["sequence"], seq["seed"])) / f"{s}_001.txt").read_text()
    codes = [ln for ln in lines.splitlines() if "," not in ln]
    assert codes[0] == "1" and "2" in codes
    after = lines.splitlines()[lines.splitlines().index("2"):][:6]
    assert after == ["2", "0", "0", "0", "0", "1"]  # 5 frames on, started again
    assert res["standard"]["user_trackers:Drifts"]["vot_failure_rate"] > 0


def test_result_files_without_a_vot_run_have_no_robustness(benched, tmp_path):
    root, suite, _, _ = benched
    folder = shutil.copytree(root / "run" / "boxes" / "fof", tmp_path / "fof-otb")
    shutil.rmtree(folder / "baseline")
    again = bench(str(suite), [], jobs=1, out=tmp_path / "out", seeds=2,
                  replays={"fof-otb": folder})
    assert all("vot_failures" not in r for r in again["runs"])
    assert again["standard"]["fof-otb"]["vot_failure_rate"] is None
    assert again["standard"]["fof-otb"]["success_auc"] > 0


def _cli(*argv, capsys):
    code = main(list(argv))
    return code, capsys.readouterr().err


@pytest.mark.slow
def test_results_that_do_not_fit_get_one_line(benched, tmp_path, capsys):
    root, suite, _, _ = benched
    folder = shutil.copytree(root / "run" / "boxes" / "camshift", tmp_path / "mine")
    (folder / "a-s4.txt").unlink()
    base = ["bench", "--suite", str(suite), "--seeds", "2", "--jobs", "1"]
    code, err = _cli(*base, "--results", str(folder), "--out", str(tmp_path / "o1"),
                     capsys=capsys)
    assert code == 2 and "has no result file for sequence a-s4" in err
    assert len(err.strip().splitlines()) == 1
    (folder / "a-s4.txt").write_text("1,2,3,4\n" * 3)
    code, err = _cli(*base, "--results", str(folder), "--out", str(tmp_path / "o2"),
                     capsys=capsys)
    assert code == 2 and f"{folder / 'a-s4.txt'} has 3 lines" in err
    code, err = _cli(*base, "--results", str(root / "run" / "boxes" / "fof"), "--out",
                     str(root / "run"), "--force", capsys=capsys)
    assert code == 2 and "lies inside" in err and "which this bench writes" in err
    fof = shutil.copytree(root / "run" / "boxes" / "fof", tmp_path / "x" / "fof")
    code, err = _cli(*base, "--trackers", "fof", "--results", str(fof), "--out",
                     str(tmp_path / "o3"), capsys=capsys)
    assert code == 2 and "named 'fof', as a tracker of this run" in err
    assert not (tmp_path / "o1" / "results.json").exists()
    saved = json.loads((root / "run" / "results.json").read_text())
    assert len(saved["runs"]) == len(benched[3]["runs"])  # the refused run wrote nothing there


def test_a_rerun_leaves_no_result_files_of_runs_that_now_have_none(tmp_path):
    from handsim.eval.bench.runner import write_texts

    old = tmp_path / "boxes" / "mine" / "a-s3.txt"
    old.parent.mkdir(parents=True)
    old.write_text("1,2,3,4\n")
    run = {"tracker": "mine", "sequence": "a", "seed": 3, "failed": "tracker mine: raised"}
    write_texts(tmp_path, [run], {})
    assert not old.exists()
