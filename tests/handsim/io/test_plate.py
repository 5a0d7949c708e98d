"""The hand over a plate: the plate untouched beside it, the hand drawn with exact truth, the face
found, and clean errors for plates that cannot be one."""

import dataclasses

import helpers
import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.errors import ScenarioError
from handsim.io.video import fit_frame
from handsim.render.labels import FACE_SKIN
from handsim.world.plate_track import plate_index
from handsim.world.scenario import load_scenario


def over(plate, frames=40, name="quick/101", **scene):
    s = load_scenario(name)
    return dataclasses.replace(s, frames=frames, scene=dataclasses.replace(
        s.scene, plate=str(plate), **scene))


def run(env, steps, seed=0):
    """(frame, info, moving layer) of each frame, one at a time (the env's truth is that
    frame's while the caller looks at it)."""
    obs, info = env.reset(seed=seed)
    yield obs, info, env._layer
    for _ in range(steps):
        obs, _, _, _, info = env.step(np.array([320, 240], np.float32))
        yield obs, info, env._layer


def outside_layer(layer, shape):
    keep = np.ones(shape, bool)
    (x, y), (h, w) = layer.origin, layer.label.shape
    keep[max(y, 0):max(y + h, 0), max(x, 0):max(x + w, 0)] = False
    return keep


def test_the_plate_is_untouched_beside_the_hand_and_the_hand_is_drawn(plate_video):
    env = HandTrackingEnv(over(plate_video[0]))
    seen = 0
    for k, (obs, info, layer) in enumerate(run(env, 30)):
        plate = env.plate.frames[plate_index(k, 30, env.plate.track.fps, env.plate.track.count)]
        keep = outside_layer(layer, obs.shape[:2])
        assert keep.mean() > 0.3
        assert np.array_equal(obs[keep], plate[keep])  # the plate keeps its own pixels
        mask = env.hand_mask()
        if info["hand_visible_fraction"] > 0.5:
            seen += 1
            diff = np.abs(obs[mask].astype(int) - plate[mask].astype(int)).mean()
            assert diff > 8  # the hand really is drawn where its truth says
    assert seen > 20


def test_the_face_is_found_where_the_drawn_face_is(plate_video):
    env = HandTrackingEnv(over(plate_video[0]))
    faces = env.plate.track.faces
    ys, xs = np.nonzero(_plate_labels(plate_video) == FACE_SKIN)  # face and neck
    cx = faces[:, 0] + faces[:, 2] / 2
    cy = faces[:, 1] + faces[:, 3] / 2
    assert np.all(np.abs(cx - np.median(xs)) < 0.15 * faces[:, 2])
    assert np.all((cy > ys.min()) & (cy < np.median(ys) + 0.1 * faces[:, 3]))


def _plate_labels(plate_video):
    import tomllib

    from handsim.world.scenario import parse_scenario

    sc = parse_scenario(tomllib.loads(helpers.PLATE_SCENARIO.format(frames=40)), "p", "p")
    env = HandTrackingEnv(sc)
    env.reset(seed=sc.seed)
    return env.ground_truth()[1]


def test_over_face_is_exact_against_the_face_box(plate_video):
    env = HandTrackingEnv(over(plate_video[0], frames=90))
    both = 0
    for k, (_, info, _) in enumerate(run(env, 89)):
        x, y, w, h = np.round(env.plate.track.face_at(k, 30)).astype(int)
        mask = env.hand_mask()
        if k % 10 == 0:  # the labels: face in the face box, background elsewhere, under the arm
            labels = env.ground_truth()[1]
            still = labels[(labels != 1) & (labels != 2) & (labels != 5)]
            assert np.count_nonzero(still == FACE_SKIN) <= w * h
            box = labels[y:y + h, x:x + w]
            assert np.all((box == FACE_SKIN) | (box == 1) | (box == 2) | (box == 5))
            assert set(np.unique(still)) <= {0, FACE_SKIN}
        on_face = np.count_nonzero(mask[y:y + h, x:x + w])
        visible = np.count_nonzero(mask)
        assert info["over_face"] == (visible > 0 and on_face >= 0.10 * visible)
        both += info["over_face"]
    assert both > 0  # quick/101 crosses the face


def test_same_seed_same_frames(plate_video):
    a = [s[0] for s in run(HandTrackingEnv(over(plate_video[0])), 12, seed=5)]
    b = [s[0] for s in run(HandTrackingEnv(over(plate_video[0])), 12, seed=5)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_a_plate_shorter_than_the_scenario_plays_back_and_forth(plate_video):
    env = HandTrackingEnv(over(plate_video[0], plate_frames=(0, 11)))
    assert env.plate.track.count == 12
    for k, (obs, _, layer) in enumerate(run(env, 39)):
        if k not in (5, 11, 20, 30):
            continue
        keep = outside_layer(layer, obs.shape[:2])
        want = env.plate.frames[plate_index(k, 30, 30, 12)]
        assert np.array_equal(obs[keep], want[keep])
    assert plate_index(20, 30, 30, 12) == 2


@pytest.mark.parametrize("size", [(320, 240), (960, 540)])
def test_a_plate_of_another_size_is_fitted(tmp_path, size):
    folder, shots = helpers.write_plate(tmp_path, frames=12, size=size, video=False)
    env = HandTrackingEnv(over(folder, frames=12))
    assert all(f.shape == (480, 640, 3) for f in env.plate.frames)
    obs, info = env.reset(seed=0)
    assert obs.shape == (480, 640, 3) and info["hand_visible_fraction"] > 0
    if size == (960, 540):  # 16:9 is cropped at the sides, not squeezed
        fitted = fit_frame(np.zeros((540, 960, 3), np.uint8))
        assert fitted.shape == (480, 640, 3)
    face = env.plate.track.faces[0]
    assert 60 < face[2] < 250  # found, at the fitted frame's scale


def test_a_plate_without_a_face_is_refused_in_one_line(tmp_path):
    import cv2

    folder = tmp_path / "wall"
    folder.mkdir()
    rng = np.random.default_rng(0)
    for k in range(5):
        cv2.imwrite(str(folder / f"{k}.png"), rng.integers(90, 110, (480, 640, 3), np.uint8))
    with pytest.raises(ScenarioError, match="no face found.*face_box"):
        HandTrackingEnv(over(folder, frames=5))


def test_a_given_face_box_is_the_face(tmp_path):
    import cv2

    folder = tmp_path / "wall"
    folder.mkdir()
    for k in range(3):
        cv2.imwrite(str(folder / f"{k}.png"), np.full((480, 640, 3), 120, np.uint8))
    env = HandTrackingEnv(over(folder, frames=3, face_box=(300, 100, 120, 140)))
    env.reset(seed=0)
    labels = env.ground_truth()[1]
    box = np.zeros(labels.shape, bool)
    box[100:240, 300:420] = True
    assert not np.any(labels[~box] == FACE_SKIN)
    assert np.all(np.isin(labels[box], (FACE_SKIN, 1, 2, 5)))  # face, or the arm over it
    assert np.count_nonzero(labels == FACE_SKIN) > 0


@pytest.mark.parametrize("what, says", [("missing", "does not exist"),
                                        ("empty", "no frames"), ("text", "not a video")])
def test_a_plate_that_is_not_one_says_so(tmp_path, what, says):
    path = tmp_path / what
    if what == "empty":
        path.mkdir()
    elif what == "text":
        path = tmp_path / "notes.mp4"
        path.write_text("not a video")
    with pytest.raises(ScenarioError, match=says):
        HandTrackingEnv(over(path, frames=5))


def test_the_hand_takes_the_plate_persons_skin(plate_video):
    env = HandTrackingEnv(over(plate_video[0]))
    own = env.plate.skin_rgb
    other = HandTrackingEnv(over(plate_video[0], plate_skin=False))
    assert own is not None and np.all(own > 0)
    env.reset(seed=0)
    other.reset(seed=0)
    assert not np.allclose(env._renderer.arm.colours["palm"], other._renderer.arm.colours["palm"])
