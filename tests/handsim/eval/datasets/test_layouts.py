"""The dataset layouts' files, written from tiny hand-made sequences: names, contents, GOT-10k's
cover levels."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.eval.datasets import layouts
from handsim.eval.datasets.layouts import LAYOUTS, SequenceTruth

#: Four frames: whole, cut by the right border, absent, partly hidden inside the frame.
BOXES = np.array([[10, 20, 30, 40], [610, 5, 30, 50], [0, 0, 0, 0], [100, 100, 20, 10]])
VISIBLE = np.array([1.0, 0.42, 0.0, 0.95])
SIZE = (640, 480)


def _truth(**about) -> SequenceTruth:
    return SequenceTruth("quick-000-s1", BOXES, VISIBLE, SIZE, 30.0, about)


def test_cover_levels_are_got10ks_visible_ratio_bins():
    visible = [0.0, 0.01, 0.1499, 0.15, 0.2999, 0.30, 0.45, 0.60, 0.75, 0.8999, 0.90, 0.999, 1.0]
    assert layouts.cover_levels(visible).tolist() == [0, 1, 1, 2, 2, 3, 4, 5, 6, 6, 7, 7, 8]


def test_only_a_partly_seen_hand_on_the_border_is_cut_by_the_image():
    assert layouts.cut_by_image(BOXES, VISIBLE, SIZE).tolist() == [False, True, False, False]
    # On the left and top edges too; a whole hand touching the border is not cut.
    boxes = np.array([[0, 50, 10, 10], [50, 0, 10, 10], [0, 0, 10, 10]])
    assert layouts.cut_by_image(boxes, [0.5, 0.5, 1.0], SIZE).tolist() == [True, True, False]


def test_otb_writes_one_box_a_line_and_zeros_where_the_hand_is_absent():
    assert layouts.otb_files(_truth(), "jpg") == {
        "groundtruth_rect.txt": "10,20,30,40\n610,5,30,50\n0,0,0,0\n100,100,20,10\n"}


def test_got10k_writes_its_boxes_labels_and_meta_info():
    files = layouts.got10k_files(_truth(scenario="quick/000", seed=1, first_frame=12), "jpg")
    assert files["groundtruth.txt"] == ("10.0000,20.0000,30.0000,40.0000\n"
                                        "610.0000,5.0000,30.0000,50.0000\n"
                                        "0.0000,0.0000,0.0000,0.0000\n"
                                        "100.0000,100.0000,20.0000,10.0000\n")
    assert files["absence.label"] == "0\n0\n1\n0\n"
    assert files["cover.label"] == "8\n3\n0\n7\n"
    assert files["cut_by_image.label"] == "0\n1\n0\n0\n"
    meta = files["meta_info.ini"].splitlines()
    assert meta[0] == "[METAINFO]"
    # As got10k reads it: the lines after the first, split at ": ".
    fields = dict(line.split(": ") for line in meta[1:])
    assert fields == {"object_class": "hand", "anno_fps": "30Hz", "resolution": "(640, 480)",
                      "scenario": "quick/000", "seed": "1", "first_frame": "12"}


def test_a_meta_value_stays_one_line_got10k_can_split():
    files = layouts.got10k_files(_truth(scenario="a: b\nc"), "jpg")
    assert files["meta_info.ini"].splitlines()[-1] == "scenario: a:b c"


def test_vot_writes_its_sequence_file_and_the_toolkits_absent_region():
    files = layouts.vot_files(_truth(), "png")
    assert files["groundtruth.txt"] == "10,20,30,40\n610,5,30,50\n0\n100,100,20,10\n"
    assert files["sequence"] == ("channel.default=color\nchannels.color=color/%08d.png\n"
                                 "format=default\nfps=30\nname=quick-000-s1\n")


@pytest.mark.parametrize("fmt, first, folder, listing", [
    ("otb", "img/0001.jpg", "", None),
    ("got10k", "00000001.jpg", "val", "val/list.txt"),
    ("vot", "color/00000001.jpg", "", "list.txt"),
])
def test_each_layout_names_its_frames_from_1(fmt, first, folder, listing):
    layout = LAYOUTS[fmt]
    assert layout.frame_name(1, "jpg") == first
    assert layout.frame_name(12345, "png").endswith("12345.png")
    assert (layout.sequences, layout.listing) == (folder, listing)
    assert layout.truth in layout.annotate(_truth(), "jpg")


def test_boxes_and_visible_fractions_must_match_in_length():
    with pytest.raises(ValueError, match="boxes must be"):
        SequenceTruth("s", BOXES[:3], VISIBLE, SIZE, 30.0)
