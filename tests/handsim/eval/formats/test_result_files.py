"""Result files as OTB, GOT-10k and VOT toolkits write them: read, written back exactly, and
refused in one line naming the file and the line."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.errors import HandsimError
from handsim.eval.formats import result_files as rf
from handsim.eval.scoring import resets


def _file(tmp_path, text, name="seq.txt"):
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_boxes_centres_and_lost_lines_in_any_separator(tmp_path):
    text = "1,2,3,4\n5\t6\t7\t8\n9 10 11 12\n100,50\nnan,nan,nan,nan\n0,0,0,0\n\nNaN\n"
    got = rf.read_answers(_file(tmp_path, text), 8)
    assert got[:4] == [(1, 2, 3, 4), (5, 6, 7, 8), (9, 10, 11, 12), (100, 50)]
    assert got[4:] == [None, None, None, None]


def test_trailing_empty_lines_end_the_file(tmp_path):
    assert len(rf.read_answers(_file(tmp_path, "1,2,3,4\n1,2,3,4\n\n\n"), 2)) == 2


@pytest.mark.parametrize("text, message", [
    ("1,2,3,4\n1,2,x,4\n", "line 2: '1,2,x,4' is not numbers"),
    ("1,2,3,4\n1,2,3\n", "line 2: 3 numbers"),
    ("1,2,3,4\n7\n", "line 2: one number 7"),
    ("1,2,3,4\n", "has 1 line, its sequence 2 frames"),
    ("1,2,3,4\n" * 3, "has 3 lines, its sequence 2 frames"),
])
def test_a_file_that_does_not_fit_is_refused_naming_file_and_line(tmp_path, text, message):
    path = _file(tmp_path, text)
    with pytest.raises(HandsimError, match=message) as info:
        rf.read_answers(path, 2)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_written_boxes_read_back_exactly(tmp_path):
    rng = np.random.default_rng(0)
    boxes = rng.uniform(-5, 600, (50, 4))
    boxes[:, 2:] = np.abs(boxes[:, 2:])
    boxes[7] = np.nan
    got = rf.read_answers(_file(tmp_path, rf.box_lines(boxes)), 50)
    assert got[7] is None
    assert np.array([g for g in got if g is not None]).tolist() == \
        np.delete(boxes, 7, axis=0).tolist()
    seconds = rng.uniform(0, 0.01, 50)
    assert rf.read_times(_file(tmp_path, rf.time_lines(seconds), "t.txt"), 50).tolist() == \
        seconds.tolist()


def test_a_vot_run_reads_back_with_its_codes(tmp_path):
    codes = np.array([resets.INIT, resets.TRACKED, resets.FAILURE, resets.SKIPPED,
                      resets.INIT, resets.TRACKED], np.int8)
    boxes = np.full((6, 4), np.nan)
    boxes[[0, 1, 4, 5]] = [[1.5, 2, 3, 4]] * 4
    path = _file(tmp_path, rf.reset_lines(codes, boxes))
    assert path.read_text().splitlines()[:4] == ["1", "1.5,2.0,3.0,4.0", "2", "0"]
    got_codes, got_boxes = rf.read_reset(path, 6)
    assert got_codes.tolist() == codes.tolist()
    assert np.array_equal(got_boxes[[1, 5]], boxes[[1, 5]])
    with pytest.raises(HandsimError, match="line 1: a VOT run starts with 1"):
        rf.read_reset(_file(tmp_path, "2\n1,2,3,4\n", "bad.txt"), 2)


def test_files_are_found_in_otb_got10k_and_vot_layouts(tmp_path):
    otb = _file(tmp_path, "1,2,3,4\n", "otb/s-s1.txt")
    times = _file(tmp_path, "0.01\n", "otb/times/s-s1_time.txt")
    assert rf.find(tmp_path / "otb", "s-s1") == rf.Files(otb, times, None)
    got = _file(tmp_path, "1,2,3,4\n", "got/s-s1/s-s1_001.txt")
    got_t = _file(tmp_path, "0.01\n", "got/s-s1/s-s1_time.txt")
    vot = _file(tmp_path, "1\n", "got/baseline/s-s1/s-s1_001.txt")
    assert rf.find(tmp_path / "got", "s-s1") == rf.Files(got, got_t, vot)
    with pytest.raises(HandsimError, match=r"no result file for sequence t-s1 \(t-s1.txt"):
        rf.find(tmp_path / "otb", "t-s1")


def test_a_byte_order_mark_and_windows_line_ends_are_read(tmp_path):
    path = tmp_path / "notepad.txt"
    path.write_bytes("\ufeff1,2,3,4\r\n5,6,7,8\r\n".encode())
    assert rf.read_answers(path, 2) == [(1, 2, 3, 4), (5, 6, 7, 8)]


def test_a_negative_size_is_refused(tmp_path):
    with pytest.raises(HandsimError, match="line 2: width and height must not be negative"):
        rf.read_answers(_file(tmp_path, "1,2,3,4\n10,10,-20,5\n"), 2)


def test_a_vot_polygon_is_read_as_its_bounds(tmp_path):
    codes, boxes = rf.read_reset(_file(tmp_path, "1\n10,20,30,20,30,50,10,50\n"), 2)
    assert codes.tolist() == [resets.INIT, resets.TRACKED]
    assert boxes[1].tolist() == [10.0, 20.0, 20.0, 30.0]
