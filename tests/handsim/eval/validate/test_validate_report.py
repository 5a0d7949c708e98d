"""What ``handtrack validate`` says of each pair, and its page's pictures within a byte budget."""

from __future__ import annotations

import pytest
from test_validate_metrics import pair

from handsim.eval.validate import metrics, report


@pytest.mark.parametrize("real, twin, says", [(50, 60, "reproduced"), (50, 70, "elsewhere"),
                                              (50, None, "missed"), (None, 5, "spurious"),
                                              (None, None, "kept")])
def test_each_pair_gets_the_verdict_of_its_two_losses(real, twin, says):
    assert report.verdict(pair(real=real, twin=twin)) == says


def _doc(pairs):
    return {"real": "clips", "clips": [{"clip": "c", "frames": 100, "judged_frames": 90,
                                        "start": 3, "twin": "twins/c.toml", "notes": ["no face"],
                                        "replay_error_hw": 0.1,
                                        "strips": {"clip": "strips/c/clip.jpg",
                                                   "t": "strips/c/t.jpg"}}],
            **metrics.summary(pairs, [0.1]), "pairs": pairs}


def test_the_table_and_totals_show_every_pair_and_the_figures():
    doc = _doc([pair(tracker="t", real=50, twin=60, real_tracked=47, twin_tracked=57)])
    assert "| c | t | 47 | 57 | 100.0 % | 100.0 % | 50 | 60 | reproduced |" in report.table(doc)
    text = report.totals(doc)
    assert "| t | 47 | 57 | 52.2 % / 63.3 % |" in text
    assert "reproduced 100.0 % (1 of 1 real losses)" in text and "tau-b -" in text


def test_pictures_are_inline_until_the_budget_then_linked(tmp_path):
    (tmp_path / "strips" / "c").mkdir(parents=True)
    for name in ("clip", "t"):
        (tmp_path / "strips" / "c" / f"{name}.jpg").write_bytes(b"\xff\xd8" + b"x" * 3000)
    doc = _doc([pair(tracker="t", real=50, twin=None)])
    whole = report.page(doc, tmp_path, {})
    assert whole.count("data:image/jpeg;base64,") == 2 and "no face" in whole
    cut = report.page(doc, tmp_path, {}, limit=5000)
    assert cut.count("data:image/jpeg;base64,") == 1
    assert '<a href="strips/c/t.jpg">' in cut
