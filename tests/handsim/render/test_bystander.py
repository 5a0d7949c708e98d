"""A second person walking behind the user: moves at their speed, hidden by the user, labelled
exactly, smeared by their motion; standing, drawn as before."""

import dataclasses
import math

import cv2
import numpy as np
import pytest

from handsim.env import HandTrackingEnv
from handsim.render import person, skin
from handsim.render.blur import AXIS_TOLERANCE
from handsim.render.bystander import SECOND_PERSON_DEPTH_M, matte
from handsim.render.labels import CLOTHING, OTHER_SKIN
from handsim.world.bystander import bob_m, cadence_hz
from handsim.world.camera import Camera
from handsim.world.sampling import SECOND_PERSON_SHARE, sample_scenario
from handsim.world.scenario import load_people
from handsim.world.settings import CameraConfig, Lighting

ACTION = np.array([320, 240], np.float32)


def _walkers(short, speed=1.2, frames=120, **scene):
    s = short("extra/walkers", frames=frames)
    return dataclasses.replace(s, scene=dataclasses.replace(
        s.scene, second_person_speed_mps=speed, **scene))


def _px_per_frame(s) -> float:
    cam = Camera(hfov_deg=s.camera.hfov_deg)
    return s.scene.second_person_speed_mps * cam.scale(SECOND_PERSON_DEPTH_M) / s.camera.fps


def _in_full_view(static, frame):
    """Whether the walker's whole sprite is inside the frame at ``frame``."""
    w = static.walker
    at = w.place(frame)
    if at is None:
        return False
    x0 = at[0] - w.origin[0]
    return x0 >= 0 and x0 + w.alpha.shape[1] <= static.width


def test_a_walker_moves_by_their_speed_in_pixels(short):
    """Alone in the room (no user, no hand, still light, no noise), the walker's pixels in
    frame k + 1 are those of frame k moved by their speed times the camera's scale at their
    depth (9.2 px a frame at 1.2 m/s)."""
    s = _walkers(short, frames=100, hand=False, face=False)
    s = dataclasses.replace(s, camera=dataclasses.replace(s.camera, noise_sigma=0.0),
                            lighting=Lighting(drift=0.0, flicker=0.0))
    env = HandTrackingEnv(s)
    obs, _ = env.reset(seed=2)
    st = env.unwrapped._renderer.static
    frames, full = [obs], [_in_full_view(st, 0)]
    for _ in range(99):
        obs, *_ = env.step(ACTION)
        frames.append(obs)
        full.append(_in_full_view(st, env.unwrapped._scene.frame))
    empty = next(k for k in range(100) if st.walker.place(k) is None)
    room = frames[empty].astype(np.int16)
    shifts = []
    for k in range(99):
        if not (full[k] and full[k + 1]):
            continue
        a, b = (np.abs(frames[j] - room).sum(axis=2) > 30 for j in (k, k + 1))
        ys, xs = np.nonzero(a | b)
        box = np.s_[max(ys.min() - 3, 0):ys.max() + 4, max(xs.min() - 17, 0):xs.max() + 18]
        a, b = a[box], b[box]
        overlap = {(dx, dy): (np.roll(a, (dy, dx), axis=(0, 1)) & b).sum() / b.sum()
                   for dx in range(-16, 17) for dy in range(-2, 3)}
        best = max(overlap, key=overlap.get)
        assert overlap[best] > 0.95  # a shift explains the new frame
        shifts.append(abs(best[0]))
    assert len(shifts) >= 10
    assert np.median(shifts) == pytest.approx(_px_per_frame(s), abs=0.6)


def _placed(label, at, shape):
    """``label`` with its top left at ``at`` in an image of ``shape``, clipped."""
    out = np.zeros(shape, np.uint8)
    h, w = label.shape
    x0, y0 = max(at[0], 0), max(at[1], 0)
    x1, y1 = min(at[0] + w, shape[1]), min(at[1] + h, shape[0])
    if x1 > x0 and y1 > y0:
        out[y0:y1, x0:x1] = label[y0 - at[1]:y1 - at[1], x0 - at[0]:x1 - at[0]]
    return out


def test_the_user_hides_the_walker_and_the_labels_say_so(short):
    env = HandTrackingEnv(_walkers(short, frames=80))  # they pass behind the user by then
    env.reset(seed=0)
    st = env.unwrapped._renderer.static
    hidden_seen = 0
    for _ in range(79):
        env.step(ACTION)
        frame, offset = env.unwrapped._scene.frame, env.unwrapped._layer.head_offset
        at = st.walker.place(frame)
        if at is None:
            continue
        shape = st.base_label.shape
        walker = _placed(st.walker.label, (at[0] - st.walker.origin[0],
                                           at[1] - st.walker.origin[1]), shape)
        head = _placed(st.head.label, (st.head_at[0] + offset[0] - st.head.origin[0],
                                       st.head_at[1] + offset[1] - st.head.origin[1]), shape)
        front = np.where(head > 0, head, st.base_label)  # the user (and object) and the head
        expected = np.where(front > 0, front, walker)
        assert np.array_equal(st.labels(offset, 0, 0, st.width, st.height), expected)
        hidden = (walker > 0) & (front > 0)
        if hidden.sum() > 300:
            hidden_seen += 1
            image = st.frame(offset)
            torso = (st.base_label > 0) & (cv2.dilate(head, np.ones((9, 9), np.uint8)) == 0)
            inside = cv2.erode(torso.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
            assert np.array_equal(image[inside], st.base[inside])  # the user, untouched
            shown = cv2.erode(((walker > 0) & (front == 0)).astype(np.uint8),
                              np.ones((5, 5), np.uint8)).astype(bool)
            assert (np.abs(image[shown].astype(int) - st.back[shown]).max(axis=1) > 8).mean() \
                > 0.9  # the walker, over the room
    assert hidden_seen >= 5


def test_labels_match_pixels_on_a_black_room(short):
    """With the room and the user black, the pixels drawn are exactly the walker's labels (to
    the anti-aliased rim), skin where the labels say other skin."""
    s = _walkers(short, hand=False)
    s = dataclasses.replace(s, camera=CameraConfig(noise_sigma=0.0, exposure=0.0),
                            lighting=Lighting(drift=0.0, flicker=0.0, temperature_k=5500.0))
    env = HandTrackingEnv(s)
    env.reset(seed=1)
    st = env.unwrapped._renderer.static
    st.back[...] = 0
    st.front[0][...] = 0
    st.front[1][...] = 0
    st.base[...] = 0
    st.base_label[...] = 0
    st.head = dataclasses.replace(st.head, rgba=np.zeros_like(st.head.rgba),
                                  label=np.zeros_like(st.head.label))
    st._head_cache.clear()
    checked = 0
    for _ in range(100):
        obs, *_ = env.step(ACTION)
        _, label = env.unwrapped.ground_truth()
        walker = (label == OTHER_SKIN) | (label == CLOTHING)
        if not _in_full_view(st, env.unwrapped._scene.frame):  # labels end at the frame's edge
            continue
        checked += 1
        drawn = obs.max(axis=2) > 0
        interior = cv2.erode(walker.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        assert drawn[interior].all()
        # Anti-aliasing, and the lens blur of the drawn head, spread a few px past the labels.
        grown = cv2.dilate(walker.astype(np.uint8), np.ones((7, 7), np.uint8)).astype(bool)
        assert not (drawn & ~grown).any()
        skin_px = obs[cv2.erode((label == OTHER_SKIN).astype(np.uint8), np.ones((3, 3))) > 0]
        assert (skin_px[:, 0] > skin_px[:, 2]).mean() > 0.95  # skin: red over blue
    assert checked >= 10


def test_the_walker_is_smeared_by_their_motion_during_the_exposure(short):
    env = HandTrackingEnv(_walkers(short, speed=2.0))
    env.reset(seed=0)
    w = env.unwrapped._renderer.static.walker
    frame = next(k for k in range(120) if w.place(k) is not None)
    widths = {}
    for exposure in (0.0, 1.0):
        tile = np.zeros((480, 640, 3), np.uint8)
        w.draw(tile, (0, 0), frame, exposure)
        cols = np.flatnonzero(tile.max(axis=(0, 2)) > 0)
        widths[exposure] = cols.max() - cols.min() + 1
    # A whole frame time at 2 m/s is 15.4 px: the smear widens the walker by about that.
    assert widths[1.0] - widths[0.0] == pytest.approx(_px_per_frame(
        env.unwrapped.scenario), abs=2.5)


@pytest.mark.parametrize("speed", [0.05, 0.3, 0.7, 1.0, 1.6, 2.0])
def test_the_gait_moves_the_body_up_and_down_slower_than_a_quarter_of_the_walk(speed):
    """So the blur smears a walker along their walk alone, as it does the hand's near-axis
    motion (AXIS_TOLERANCE)."""
    top_speed = bob_m(speed) / 2 * 2 * math.pi * cadence_hz(speed)  # half the dip, times omega
    assert top_speed < AXIS_TOLERANCE * speed


def test_the_speed_changes_only_the_walker_and_the_same_seed_the_same_frames(short):
    runs = {}
    for key, speed in (("slow", 0.6), ("fast", 1.2), ("again", 1.2)):
        env = HandTrackingEnv(_walkers(short, speed=speed, frames=40))
        obs, _ = env.reset(seed=5)
        frames, boxes, centroids = [obs], [], []
        for _ in range(30):
            obs, _, _, _, info = env.step(ACTION)
            frames.append(obs)
            boxes.append(env.unwrapped._renderer.static.walker.box(env.unwrapped._scene.frame))
            centroids.append(info["hand_centroid"])
        runs[key] = frames, boxes, centroids
    assert all(np.array_equal(a, b) for a, b in zip(runs["fast"][0], runs["again"][0],
                                                     strict=True))
    np.testing.assert_array_equal(runs["slow"][2], runs["fast"][2])  # the same hand
    differs = 0
    for k in range(30):
        outside = np.ones((480, 640), bool)
        for box in (runs["slow"][1][k], runs["fast"][1][k]):
            if box is not None:
                x0, y0, x1, y1 = box
                outside[y0:y1, x0:x1] = False
        a, b = runs["slow"][0][k + 1], runs["fast"][0][k + 1]
        assert np.array_equal(a[outside], b[outside])
        differs += not np.array_equal(a, b)
    assert differs >= 20


def test_a_standing_second_person_stays_in_the_still_layers(short):
    env = HandTrackingEnv(_walkers(short, speed=0.0, frames=40))
    env.reset(seed=0)
    st = env.unwrapped._renderer.static
    assert st.walker is None and st.back is None
    def still():  # the still layers' labels (the hand passes in front of them)
        return st.labels(env.unwrapped._layer.head_offset, 0, 0, st.width, st.height)

    first = still() == OTHER_SKIN
    assert first.sum() > 500
    for _ in range(20):
        env.step(ACTION)
        assert np.array_equal(still() == OTHER_SKIN, first)


def test_a_matte_recovers_the_layer_a_draw_composites():
    """The user's torso, drawn straight onto a room and composited from its matte, match, and
    the generator moves on as one drawing moves it."""
    people = load_people()
    rng = np.random.default_rng(8)
    tone = skin.draw_tone(people["wei"].skin_rgb, rng)
    room = rng.integers(0, 256, (480, 640, 3)).astype(np.uint8)

    def draw(canvas, r):
        person.draw_torso(canvas, np.zeros((480, 640), np.uint8), people["wei"], tone,
                          (320, 150), 500, "short", np.array([0.6, -0.8]), r)

    direct, r1 = room.copy(), np.random.default_rng(9)
    draw(direct, r1)
    r2 = np.random.default_rng(9)
    rgb, alpha = matte(draw, room.shape, r2)
    composed = room.copy()
    person.composite(composed, rgb, alpha)
    assert np.abs(composed.astype(int) - direct).max() <= 1
    assert (alpha == 255).sum() > 20000 and ((alpha > 0) & (alpha < 255)).sum() > 500
    assert r1.random() == r2.random()


def test_random_scenarios_have_a_second_person_at_the_share_walking_at_the_factor():
    rng = np.random.default_rng(0)
    drawn = [sample_scenario(rng, frames=10) for _ in range(120)]
    share = np.mean([s.scene.second_person for s in drawn])
    assert abs(share - SECOND_PERSON_SHARE) < 0.1
    assert len({s.scene.second_person_speed_mps for s in drawn}) == 120  # the factor's draws
    fixed = sample_scenario(np.random.default_rng(1), second_person=True,
                            bystander_speed_mps=1.1)
    assert fixed.scene.second_person and fixed.scene.second_person_speed_mps == 1.1
