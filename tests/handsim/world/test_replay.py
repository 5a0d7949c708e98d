"""Replayed motions: a path given frame by frame is where the simulated hand goes, sized and posed
as the scenario says, with the face where the face finder would find it."""

from __future__ import annotations

import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.errors import ScenarioError
from handsim.world import replay
from handsim.world.posture import POSTURES, curl_vector
from handsim.world.scenario import parse_scenario
from tracker.face import FaceCascade

N = 40


def _replay(frames=N, **motion_and_scene):
    scene = motion_and_scene.pop("scene", {"hand_length_px": 180.0})
    path = motion_and_scene.pop("path", [[200 + 4 * k, 380 - 2 * k] for k in range(frames)])
    return parse_scenario({"frames": frames, "person": "wei",
                           "motion": {"kind": "replay", "path": path, **motion_and_scene},
                           "scene": scene}, "test", "twin")


def _run(scenario, seed=0):
    env = HandTrackingEnv(scenario)
    _, info = env.reset(seed=seed)
    infos = [info]
    for _ in range(scenario.frames - 1):
        infos.append(env.step(np.array([320, 240], np.float32))[-1])
    return env, infos


def test_the_wrist_follows_the_replayed_path_to_a_few_pixels():
    s = _replay(roll_deg=[90.0] * N)
    _, infos = _run(s)
    err = [np.hypot(*(i["hand_keypoints"][0] - np.array(p)))
           for i, p in zip(infos, s.motion.path[:N], strict=True)]
    assert np.median(err) < 3.0 and max(err) < 8.0, err


def test_the_hand_has_the_length_in_pixels_the_scene_asks():
    for px in (120.0, 240.0):
        _, infos = _run(_replay(roll_deg=[90.0] * N, scene={"hand_length_px": px}))
        kp = infos[-1]["hand_keypoints"]
        assert abs(np.hypot(*(kp[12] - kp[0])) - px) < 0.05 * px


def test_the_palm_turns_as_roll_deg_says():
    _, infos = _run(_replay(roll_deg=[0.0] * N))  # the fingers point to the image's right
    kp = infos[-1]["hand_keypoints"]
    d = kp[9] - kp[0]
    assert d[0] > 5 * abs(d[1])


def test_fitted_curls_close_the_hand_and_name_the_posture():
    curl = [[0.0] * 5] * (N // 2) + [[1.0] * 5] * (N // 2)
    _, infos = _run(_replay(curl=curl, roll_deg=[90.0] * N))
    assert infos[0]["posture"] == "open" and infos[-1]["posture"] == "fist"
    open_kp, fist_kp = infos[N // 2 - 1]["hand_keypoints"], infos[-1]["hand_keypoints"]
    reach = lambda kp: np.hypot(*(kp[12] - kp[0]))  # noqa: E731
    assert reach(fist_kp) < 0.7 * reach(open_kp)


def test_curl_ends_are_the_open_hand_and_the_fist():
    assert np.allclose(curl_vector([0] * 5), POSTURES["open"].vector())
    assert np.allclose(curl_vector([1] * 5)[:16], POSTURES["fist"].vector()[:16])
    named = replay.posture_curls()
    assert np.allclose(named["open"], 0) and np.allclose(named["fist"][1:], 1)


def test_the_drawn_head_is_where_the_face_box_says():
    box = [300.0, 90.0, 120.0, 120.0]
    env = HandTrackingEnv(_replay(scene={"hand_length_px": 150.0, "face_box": box, "hand": False}))
    obs, _ = env.reset(seed=0)
    found = FaceCascade().find(obs)
    assert found is not None
    centre = found[:2] + found[2:] / 2
    assert np.hypot(*(centre - (360, 150))) < 15 and abs(found[3] - 120) < 20, found


def test_no_face_draws_no_user():
    env = HandTrackingEnv(_replay(scene={"hand_length_px": 150.0, "face": False}))
    env.reset(seed=0)
    _, labels = env.unwrapped.ground_truth()
    assert not np.isin(labels, (3,)).any()  # no face or neck skin


def test_a_replay_is_deterministic():
    s = _replay(curl=[[0.3] * 5] * N)
    a = [i["hand_keypoints"] for i in _run(s)[1]]
    b = [i["hand_keypoints"] for i in _run(s)[1]]
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("motion, message", [
    ({"kind": "replay"}, "motion.path"),
    ({"kind": "across_face", "path": [[1, 1]] * 10}, "motion.path"),
    ({"kind": "replay", "path": [[1, 1]] * 10, "curl": [[0] * 5] * 9}, "motion.curl"),
    ({"kind": "replay", "path": [[1, 1]] * 5}, "fewer than"),
])
def test_a_malformed_replay_is_one_line(motion, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario({"frames": 10, "person": "wei", "motion": motion}, "t.toml", "t")


def test_a_path_factor_on_a_replay_is_refused():
    with pytest.raises(ScenarioError, match="cannot apply to a replayed motion"):
        parse_scenario({"frames": 10, "person": "wei", "factors": {"speed_mps": 1.0},
                        "motion": {"kind": "replay", "path": [[1, 1]] * 10}}, "t.toml", "t")
