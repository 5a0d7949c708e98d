"""``validate --baseline``'s comparison, and finding the clips of a folder and its subfolders."""

from __future__ import annotations

from pathlib import Path

import pytest
from test_validate_metrics import pair

from handsim.errors import HandsimError
from handsim.eval.validate import gate
from handsim.eval.validate.clips import find_clips


def _good():
    """Two trackers on one clip, both losses reproduced, totals in the same order."""
    return [pair("x", "a", real=20, twin=22, real_tracked=20, twin_tracked=22),
            pair("x", "b", real=80, twin=85, real_tracked=80, twin_tracked=85)]


def test_the_same_figures_are_no_drop():
    c = gate.compare(_good(), _good())
    assert not c.regressions and c.shared == 2
    assert "no drop" in gate.report(c, Path("old.json"))


def test_a_drop_of_reproduced_is_a_regression_and_said():
    now = _good()
    now[0] = {**now[0], "twin_lost_at": None, "twin_tracked": 100}  # a's loss no longer shown
    c = gate.compare(now, _good())
    assert [ch.name for ch in c.regressions] == ["reproduced", "tau"]
    text = gate.report(c, Path("old.json"))
    assert "reproduced: 1.000 -> 0.500 DROPPED" in text
    assert "reproduced and tau dropped" in text


def test_a_figure_becoming_undefined_where_the_baseline_had_one_is_a_drop():
    now = [{**p, "twin_tracked": 50} for p in _good()]  # twin totals tie: no order
    assert [ch.name for ch in gate.compare(now, _good()).regressions] == ["tau"]


def test_spurious_is_shown_but_never_fails_and_an_undefined_baseline_gates_nothing():
    now = [*_good(), pair("x", "c", real=None, twin=5)]
    base = [*_good(), pair("x", "c")]
    c = gate.compare(now, base)
    assert not c.regressions
    assert [(ch.name, ch.baseline, ch.now) for ch in c.changes][2] == ("spurious", 0.0,
                                                                       pytest.approx(1 / 3))
    assert not gate.compare(_good(), [pair("x", "a"), pair("x", "b")]).regressions


def test_only_shared_pairs_are_compared_and_the_rest_listed():
    base = [*_good(), pair("y", "a", real=5, twin=None)]  # an unreproduced loss elsewhere
    c = gate.compare(_good(), base)
    assert not c.regressions and c.only_baseline == ["y/a"] and c.only_now == []
    assert "pairs only in the baseline: y/a" in gate.report(c, Path("old.json"))


def _touch(path: Path, text: str = "") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_clips_are_found_in_subfolders_named_by_their_path(tmp_path):
    _touch(tmp_path / "a.mp4")
    _touch(tmp_path / "a.truth.csv")
    _touch(tmp_path / "no_truth.mov")
    _touch(tmp_path / "seated" / "000001.jpg")
    _touch(tmp_path / "seated" / "truth.csv")
    _touch(tmp_path / "two" / "b.MOV")
    _touch(tmp_path / "two" / "b.truth.csv")
    _touch(tmp_path / "two" / "deeper" / "a.mp4")
    _touch(tmp_path / "two" / "deeper" / "a.truth.csv")
    found = find_clips(tmp_path)
    assert [c.name for c in found] == ["a", "seated", "two/b", "two/deeper/a"]
    assert found[1].source == str(tmp_path / "seated")
    assert found[1].truth == tmp_path / "seated" / "truth.csv"
    assert found[2].truth == tmp_path / "two" / "b.truth.csv"


def test_a_folder_without_clips_or_with_two_clips_of_one_name_is_one_line(tmp_path):
    _touch(tmp_path / "a.mp4")
    with pytest.raises(HandsimError, match="holds no clip with a truth file"):
        find_clips(tmp_path)
    with pytest.raises(HandsimError, match="is not a folder"):
        find_clips(tmp_path / "a.mp4")
    _touch(tmp_path / "a.truth.csv")
    _touch(tmp_path / "a" / "truth.csv")
    with pytest.raises(HandsimError, match="are both clip 'a'"):
        find_clips(tmp_path)
