"""Twins: a scenario made from a clip's measurements that loads, renders and replays the clip's
hand (its wrist's path, size and posture) with the face where the clip has it; plates are
hand-free frames only."""

from __future__ import annotations

import tomllib

import cv2
import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.errors import HandsimError
from handsim.eval.formats.landmarks_csv import keypoint_box
from handsim.eval.twin.clip import RealClip, read_clip
from handsim.eval.twin.make import make_twin
from handsim.eval.twin.writer import to_toml, write_twin
from handsim.world.chromaticity import chromaticity
from handsim.world.scenario import load_scenario, parse_scenario

N = 24
#: The synthetic clip's skin and hand length (conftest.py).
SKIN, HAND_PX = (200, 150, 125), 140.0


@pytest.fixture(scope="module")
def synthetic(hand, synthetic_clip):
    clip = synthetic_clip(N)
    return clip, make_twin(clip, hand=hand)


def test_a_twin_is_a_replay_scenario_of_the_clips_length(synthetic):
    clip, twin = synthetic
    s = parse_scenario(twin.scenario, "twin", twin.name)
    assert s.frames == len(clip) and s.motion.kind == "replay" and s.seed == 0
    assert s.camera.fps == 30.0 and len(s.motion.curl) == len(s.motion.roll_deg) == len(clip)
    path = np.array(s.motion.path)
    assert np.allclose(path[[0, 10]], clip.landmarks[[0, 10], 0], atol=0.06)
    assert np.allclose(path[5], (path[4] + path[6]) / 2, atol=0.06)  # the missed frame
    assert abs(s.scene.hand_length_px - HAND_PX) < 1.0


def test_a_clip_without_a_face_gets_a_twin_without_one_and_says_so(synthetic):
    _, twin = synthetic
    assert twin.scenario["scene"]["face"] is False and "face_box" not in twin.scenario["scene"]
    assert "no face found in synthetic: the twin draws none" in twin.notes


def test_the_twins_skin_is_on_the_skin_locus_near_the_hands(synthetic):
    _, twin = synthetic
    skin = np.array(twin.scenario["person"]["skin_rgb"])
    parse_scenario(twin.scenario, "twin", "t")  # the Person validator takes it
    assert np.abs(chromaticity(skin) - chromaticity(np.array(SKIN))).max() < 0.03


def test_the_twin_is_a_small_file_that_loads_back(synthetic, tmp_path):
    _, twin = synthetic
    path = write_twin(twin, tmp_path / "t.toml")
    text = path.read_text()
    assert len(text.splitlines()) < 4 * N + 80  # one line a frame per per-frame key
    data = tomllib.loads(text)
    assert data == twin.scenario
    assert all(round(v, 1) == v for p in data["motion"]["path"] for v in p)
    assert all(round(v, 2) == v for c in data["motion"]["curl"] for v in c)
    assert load_scenario(path).frames == N


def test_the_twin_toml_refuses_an_unordered_mapping():
    with pytest.raises(ValueError, match="motion table must come last"):
        to_toml({"motion": {"kind": "replay"}, "frames": 3})


def test_write_twin_refuses_to_overwrite_an_input(synthetic, tmp_path):
    _, twin = synthetic
    truth = tmp_path / "t.toml"
    truth.write_text("x")
    with pytest.raises(HandsimError, match="would overwrite the input --truth"):
        write_twin(twin, truth, {"--truth": truth})
    assert truth.read_text() == "x"


def test_plate_frames_that_hold_the_hand_are_refused(hand, synthetic_clip, tmp_path):
    clip = synthetic_clip(8)
    with pytest.raises(HandsimError, match=r"frames 3:6 of synthetic hold the hand \(frame 3\)"):
        make_twin(clip, (3, 6), tmp_path / "p.plate", hand=hand)
    with pytest.raises(HandsimError, match="has 8 frames"):
        make_twin(clip, (3, 9), tmp_path / "p.plate", hand=hand)
    assert not (tmp_path / "p.plate").exists()


def test_a_clip_whose_truth_never_sees_the_hand_is_one_line(hand, synthetic_clip):
    clip = synthetic_clip(4)
    blind = RealClip(clip.name, clip.source, clip.fps, clip.frames, clip.centroid, clip.box,
                     np.zeros(4), None)
    with pytest.raises(HandsimError, match="shows the hand in none of its 4 frames"):
        make_twin(blind, hand=hand)


# -- a round trip through the simulator ------------------------------------------------------

SIM_N, HIDDEN = 40, 6  # frames; the first HIDDEN keep the hand below the picture
SOURCE_PX = 120.0  # the simulated source's hand length


def _source_scenario():
    """A hand held below the picture, raised into it and moved slowly up and right."""
    ease = (1 - np.cos(np.linspace(0, np.pi, 20))) / 2  # a smooth start and stop
    rise = [[260.0, 610.0 - 210.0 * e] for e in ease[1:]]
    path = [[260.0, 610.0]] * HIDDEN + rise + [[260.0 + 1.5 * k, 400 - k]
                                               for k in range(1, SIM_N - HIDDEN - len(rise) + 1)]
    curl = [[0.0] * 5] * 20 + [[0.6] * 5] * (SIM_N - 20)
    return parse_scenario({"frames": SIM_N, "person": "wei", "camera": {"fps": 30.0},
                           "motion": {"kind": "replay", "path": path, "curl": curl,
                                      "roll_deg": [100.0 - k for k in range(SIM_N)]},
                           "scene": {"hand_length_px": SOURCE_PX,
                                     "face_box": [300, 70, 130, 130]}}, "source", "source")


def _write_as_real(folder, scenario) -> tuple[list[dict], list[np.ndarray]]:
    """Render ``scenario`` into ``folder`` as the shared real clips are: frames as images, the
    truth and landmarks.csv as the outside detector writes them (the keypoints' mean and
    bounds; landmarks only where the hand is fully in view)."""
    env = HandTrackingEnv(scenario)
    obs, info = env.reset(seed=1)
    infos, frames = [info], [obs]
    for _ in range(scenario.frames - 1):
        obs, *_, info = env.step(np.array([320, 240], np.float32))
        infos.append(info)
        frames.append(obs)
    folder.mkdir()
    truth = ["frame,cx,cy,x,y,w,h,visible"]
    marks = ["file,detected,handedness,score," + ",".join(f"x{k},y{k}" for k in range(21))]
    for k, (img, i) in enumerate(zip(frames, infos, strict=True)):
        name = f"{k + 1:06d}.png"
        cv2.imwrite(str(folder / name), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
        kp = i["hand_keypoints"]
        if i["hand_visible_fraction"] == 1.0 and (kp >= 0).all() and (kp < (640, 480)).all():
            (cx, cy), (x, y, w, h) = kp.mean(0), keypoint_box(kp)
            truth.append(f"{k},{cx},{cy},{x},{y},{w},{h},1")
            marks.append(f"{name},1,Right,0.9," + ",".join(f"{v:.2f}" for v in kp.ravel()))
        else:
            truth.append(f"{k},,,,,,,0")
            marks.append(f"{name},0,,," + "," * 41)
    (folder / "truth.csv").write_text("\n".join(truth) + "\n")
    (folder / "landmarks.csv").write_text("\n".join(marks) + "\n")
    return infos, frames


@pytest.mark.slow
def test_a_twin_of_a_simulated_clip_replays_it_over_its_own_plate(tmp_path, hand):
    source = _source_scenario()
    folder = tmp_path / "sim"
    src_infos, _ = _write_as_real(folder, source)
    clip = read_clip(str(folder), folder / "truth.csv", folder / "landmarks.csv")
    assert clip.visible[:HIDDEN].max() == 0 and clip.visible[HIDDEN + 12:].min() == 1
    with pytest.raises(HandsimError, match="hold the hand"):
        make_twin(clip, (0, HIDDEN + 12), tmp_path / "twin.plate", hand=hand)
    twin = make_twin(clip, (0, HIDDEN - 1), tmp_path / "twin.plate", hand=hand)
    assert sorted(p.name for p in (tmp_path / "twin.plate").iterdir()) == [
        f"{k:06d}.png" for k in range(HIDDEN)]
    path = write_twin(twin, tmp_path / "twin.toml")
    assert tomllib.loads(path.read_text())["scene"]["plate"] == "twin.plate"
    s = load_scenario(path)
    face = np.array(s.scene.face_box)
    assert np.hypot(*(face[:2] + face[2:] / 2 - (365, 135))) < 20 and abs(face[2] - 130) < 25
    assert abs(s.scene.hand_length_px - SOURCE_PX) < 0.05 * SOURCE_PX
    env = HandTrackingEnv(s)
    _, info = env.reset(seed=s.seed)
    errors, wrist = [], []
    for k in range(SIM_N):
        if k:
            info = env.step(np.array([320, 240], np.float32))[-1]
        kp = info["hand_keypoints"]
        if clip.visible[k] > 0:
            wrist.append(np.hypot(*(kp[0] - s.motion.path[k])))
            errors.append(np.hypot(*(kp.mean(0) - clip.centroid[k])) / clip.box[k, 2])
    assert len(wrist) > SIM_N / 2 and np.median(wrist) < 5.0, wrist
    # The goal on real clips is 0.15 hand widths; a simulated source replays to about 0.09.
    assert np.median(errors) < 0.12, errors
    seen = clip.visible > 0
    source_wrist = np.array([i["hand_keypoints"][0] for i in src_infos])[seen]
    assert np.abs(source_wrist - np.array(s.motion.path)[seen]).max() < 0.06  # to 0.1 px
