"""handtrack postures: every posture side by side, each tile showing a different hand."""

from __future__ import annotations

import cv2
import numpy as np

from handsim.cli import main
from handsim.eval.fidelity.posture_sheet import TILE_PX
from handsim.world.scenario import POSTURES


def test_the_sheet_shows_every_posture_each_different(tmp_path, capsys):
    out = tmp_path / "postures.png"
    assert main(["postures", "quick/000", "--out", str(out)]) == 0
    image = cv2.imread(str(out))
    assert image.shape == (TILE_PX, TILE_PX * len(POSTURES), 3)
    tiles = [image[:, k * TILE_PX:(k + 1) * TILE_PX].astype(np.float64) for k in
             range(len(POSTURES))]
    fist, open_ = tiles[POSTURES.index("fist")], tiles[POSTURES.index("open")]
    assert np.abs(fist - open_).mean() > 5  # the hands differ, not only the labels


def test_a_name_that_is_not_png_is_one_line(tmp_path, capsys):
    assert main(["postures", "--out", str(tmp_path / "p.jpg")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
