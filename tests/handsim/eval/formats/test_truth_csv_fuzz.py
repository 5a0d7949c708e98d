"""Property tests: any truth file either reads or fails with one clean HandsimError."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from handsim.errors import HandsimError
from handsim.eval.formats.truth_csv import TRUTH_HEADER, Truth, read_truth

FUZZ = settings(max_examples=200, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
cells = st.one_of(st.just(""), st.integers(-5, 700).map(str),
                  st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  st.text(alphabet="0123456789.,-eE naif\t", max_size=6))


def _read(path, data: bytes):
    path.write_bytes(data)
    try:
        truth = read_truth(path)
    except HandsimError as exc:
        assert str(exc) and "\n" not in str(exc)
        return None
    assert isinstance(truth, Truth) and len(truth) >= 1
    assert truth.centroid.shape == (len(truth), 2) and truth.box.shape == (len(truth), 4)
    # Where the truth is present it is a real box; elsewhere it is absent, never half.
    present = truth.visible > 0
    assert np.isfinite(truth.box[present]).all() and (truth.box[present][:, 2:] > 0).all()
    assert np.isnan(truth.box[~present]).all()
    assert ((truth.visible >= 0) & (truth.visible <= 1)).all()
    return truth


@FUZZ
@given(rows=st.lists(st.lists(cells, min_size=1, max_size=9), max_size=8),
       header=st.booleans())
def test_random_rows_read_or_fail_cleanly(tmp_path, rows, header):
    text = (",".join(TRUTH_HEADER) + "\n" if header else "") + \
        "".join(",".join(r) + "\n" for r in rows)
    _read(tmp_path / "t.csv", text.encode())


@FUZZ
@given(data=st.binary(max_size=400))
def test_random_bytes_read_or_fail_cleanly(tmp_path, data):
    _read(tmp_path / "t.txt", data)


@FUZZ
@given(boxes=st.lists(st.tuples(st.floats(0, 600), st.floats(0, 400), st.floats(0, 200),
                                st.floats(0, 200), st.floats(0, 1)), min_size=1, max_size=20))
def test_valid_files_read_back_exactly(tmp_path, boxes):
    lines = [",".join(TRUTH_HEADER)]
    for k, (x, y, w, h, v) in enumerate(boxes):
        lines.append(f"{k},{x + w / 2!r},{y + h / 2!r},{x!r},{y!r},{w!r},{h!r},{v!r}")
    truth = _read(tmp_path / "t.csv", ("\n".join(lines) + "\n").encode())
    assert truth is not None and len(truth) == len(boxes)
    for k, (x, y, w, h, v) in enumerate(boxes):
        if v > 0 and w > 0 and h > 0:
            assert truth.visible[k] == v and tuple(truth.box[k]) == (x, y, w, h)
        else:
            assert truth.visible[k] == 0 and math.isnan(truth.box[k, 0])
