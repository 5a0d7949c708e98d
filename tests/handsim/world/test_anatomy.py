"""The rig's proportions are real hands' (measured, shipped in anatomy.toml), and the measure
itself: the same ratios from keypoints however the hand is placed, widths read from images."""

from __future__ import annotations

import json

import cv2
import numpy as np
import pytest

from handsim.cli import main
from handsim.eval.fidelity import proportions as ea
from handsim.world import anatomy

_keypoints = anatomy.rig_keypoints


def test_the_open_rig_lies_inside_the_measured_quartiles_of_every_ratio():
    measured, rig = anatomy.measured(), anatomy.rig_ratios("open")
    assert len(measured) >= 27 and set(measured) <= set(rig)
    outside = {k: (round(rig[k], 3), m["q25"], m["q75"]) for k, m in measured.items()
               if not m["q25"] <= rig[k] <= m["q75"]}
    assert not outside


def test_the_measured_data_are_real_hands_not_the_old_rig():
    # The hand rebuilt from landmarks: a middle finger about as long as the palm, the little
    # finger's MCP well below the index's.
    m = anatomy.measured()
    assert 0.85 < m["middle_length"]["median"] < 1.05
    assert m["little_mcp_along"]["median"] < m["index_mcp_along"]["median"] - 0.15
    assert all(v["sources"] >= 2 for v in m.values())


def test_ratios_ignore_where_the_hand_is_its_size_and_its_side():
    kp = _keypoints("open")
    a = np.radians(37.0)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    moved = 240.0 * kp @ rot.T + [310.0, 122.0]
    mirrored = moved * [-1.0, 1.0]  # a left hand
    base = anatomy.ratios(kp)
    for other in (anatomy.ratios(moved), anatomy.ratios(mirrored)):
        assert other == pytest.approx(base, abs=1e-9)


def test_only_straight_fingers_count_as_open():
    assert anatomy.straight(_keypoints("open")) and anatomy.straight(_keypoints("spread"))
    assert not anatomy.straight(_keypoints("fist"))
    assert not anatomy.straight(_keypoints("point"))


def _landmark_csv(path, rows):
    header = ["file", "detected"] + [f"{c}{i}" for i in range(21) for c in "xy"]
    lines = [",".join(header)]
    lines += [",".join([name, det] + [f"{v:.6f}" for v in kp.ravel()]) for name, det, kp in rows]
    path.write_text("\n".join(lines) + "\n")


def test_widths_are_read_from_the_image_across_each_finger(tmp_path):
    kp = 300.0 * _keypoints("open") * [1.0, -1.0] + [320.0, 420.0]  # image y points down
    palm = anatomy.palm_frame(kp)[2]
    widths = np.array([0.23, 0.20, 0.19, 0.16])
    image = np.full((480, 640, 3), (60, 90, 70), np.uint8)
    for chain, w in zip(anatomy.CHAINS, widths, strict=True):
        a, b = kp[chain[0]], kp[chain[3]]
        cv2.line(image, tuple(map(int, a)), tuple(map(int, b)), (120, 160, 220),
                 int(round(w * palm)), cv2.LINE_AA)
    cv2.imwrite(str(tmp_path / "hand.jpg"), image)
    _landmark_csv(tmp_path / "lm.csv", [("hand.jpg", "1", kp), ("none.jpg", "0", kp),
                                        ("fist.jpg", "1", _keypoints("fist"))])
    per_frame = ea.measure_file(tmp_path / "lm.csv")
    assert len(per_frame["index_length"]) == 1  # undetected and curled hands are left out
    got = np.array([per_frame[f"{f}_width"][0] for f in anatomy.FINGERS])
    np.testing.assert_allclose(got, widths, atol=0.025)


def test_each_source_weighs_the_same():
    long_clip = {"x": np.full(99, 1.0)}
    photo = {"x": np.array([3.0])}
    assert ea.pooled([long_clip, photo])["x"]["median"] == pytest.approx(2.0)


def test_the_command_prints_rig_against_real_and_writes_the_shipped_format(tmp_path, capsys):
    kp = 300.0 * _keypoints("open") + [320.0, 240.0]
    _landmark_csv(tmp_path / "lm.csv", [(f"{i}.jpg", "1", kp) for i in range(3)])
    out = tmp_path / "anatomy.toml"
    assert main(["anatomy", str(tmp_path / "lm.csv"), "--json", "--out", str(out)]) == 0
    rows = json.loads(capsys.readouterr().out)["ratios"]
    assert rows and [r["ratio"] for r in rows if not r["inside"]] == []  # the rig against itself
    import tomllib

    assert tomllib.loads(out.read_text())["ratios"]["middle_length"]["median"] == pytest.approx(
        anatomy.ratios(kp)["middle_length"], abs=1e-4)


def test_a_file_that_is_not_landmarks_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    assert main(["anatomy", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "landmark" in err[0]


def test_the_fist_is_laid_out_as_real_fists_are():
    # Real fists shown to a camera (the shared clips' and photos' landmarks): the PIP knuckles
    # stand out past the MCPs, the thumb rests beside the index, not across the fingers. (Real
    # fingers also converge toward the thumb by about 0.1 palm lengths, which the rig does not.)
    from handsim.world.posture import FIST_LAYOUT

    kp = anatomy.rig_keypoints("fist")
    u, n, length = anatomy.palm_frame(kp)
    local = np.stack([(kp - kp[0]) @ u, (kp - kp[0]) @ n], axis=1) / length
    for name, i in (("middle_pip", 10), ("middle_tip", 12), ("thumb_tip", 4)):
        assert np.hypot(*(local[i] - FIST_LAYOUT[name])) < 0.2, (name, local[i])
