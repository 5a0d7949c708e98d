"""The four trackers through ``tracker.make``: following, splitting, losing, determinism, errors."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import DISTRACTOR, START_BOX  # the HTFOA split clip

import tracker


def _follow(synthetic, name, path, **params):
    t = tracker.make(name, **params)
    frame, mask = synthetic.frame(*path[0])
    t.init(frame, synthetic.box(mask))
    out = []
    for c in path[1:]:
        frame, mask = synthetic.frame(*c)
        r = t.update(frame)
        ys, xs = np.nonzero(mask)
        out.append((r, np.array([xs.mean(), ys.mean()]) if len(xs) else None))
    return out


EASY = [(150 + 3 * k, 240 + 30 * np.sin(k / 10)) for k in range(60)]  # a period and up
#: Every tracker; OpenCV's MIL, ten times slower than the others, only in the slow tier (the
#: fast one follows it in test_plugins).
EVERY = [pytest.param(n, marks=pytest.mark.slow) if n == "opencv-mil" else n
         for n in tracker.names()]


@pytest.mark.parametrize("name", EVERY)
def test_every_tracker_follows_a_textured_hand_over_a_plain_background(synthetic, name):
    # The guided flock's output is its hand group's median, which sits toward the palm, where
    # the features are densest: within 20 px of the mask's centroid, the others within 10.
    limit = 20 if name == "guided" else 10
    for r, truth in _follow(synthetic, name, EASY):
        assert not r.lost
        assert np.hypot(*(np.array(r.centroid) - truth)) <= limit


@pytest.mark.parametrize("name", tracker.PUBLISHED)  # OpenCV's trackers never say "lost"
def test_lost_when_the_hand_leaves_the_frame(synthetic, name):
    path = [(200 - 8 * k, 240) for k in range(60)]  # out through the left edge by frame 40
    results = _follow(synthetic, name, path)
    assert results[-1][0].lost
    first = next(i for i, (r, _) in enumerate(results) if r.lost)
    assert first >= 10  # not lost while the hand is still in view


@pytest.mark.parametrize("name", EVERY)
def test_the_same_seed_gives_the_same_trajectory(synthetic, name):
    a = [r.centroid for r, _ in _follow(synthetic, name, EASY[:20])]
    b = [r.centroid for r, _ in _follow(synthetic, name, EASY[:20])]
    assert a == b


def _drag(synthetic, name):
    t = tracker.make(name)
    frame, _ = synthetic.frame(260, 240, DISTRACTOR)
    first = t.init(frame, START_BOX)
    steps = []
    for k in range(1, 60):
        frame, mask = synthetic.frame(260 - 4 * k, 240, DISTRACTOR)
        steps.append((t.update(frame), np.nonzero(mask)[1].mean()))
    return first, steps


def test_htfoa_splits_at_a_held_third_merges_into_the_moving_part_and_fof_is_left_between(
        synthetic):
    first, steps = _drag(synthetic, "htfoa")
    held = first.points[:, 0] >= DISTRACTOR[0]
    assert 0.2 <= held.mean() <= 0.45  # about a third start on the patch
    split = [k for k, (r, _) in enumerate(steps) if r.groups.any()]
    assert split, "the flock never split"
    s0 = split[0]
    groups = steps[s0][0].groups
    on_patch = steps[s0][0].points[:, 0] >= DISTRACTOR[0]
    assert on_patch.sum() >= 5 and len(set(groups[on_patch])) == 1  # the held ones: one side
    # Merged within xi_t = 10 frames of the split, into the hand, and stays there.
    merged = next(k for k in range(s0, len(steps)) if not steps[k][0].groups.any())
    assert merged - s0 <= 10
    for r, hand_x in steps[merged:]:
        assert abs(r.centroid[0] - hand_x) < 15
        assert (r.points[:, 0] < DISTRACTOR[0]).all()
    # FoF on the same clip, at the same frame: its mean trails toward the obstacle (held back by
    # HandVu's re-seeding: copies of the lost features land on skin around the centre).
    _, fof = _drag(synthetic, "fof")
    r, hand_x = fof[merged]
    assert hand_x + 5 < r.centroid[0] < (DISTRACTOR[0] + DISTRACTOR[2]) / 2


def test_names_and_unknown_names():
    assert tracker.names()[:6] == ["guided", "htfoa", "fof", "msepf", "camshift", "opencv-mil"]
    assert tracker.PUBLISHED == ("htfoa", "fof", "msepf", "camshift")
    with pytest.raises(ValueError, match="unknown tracker 'kcf'; choose one of guided, htfoa, fof"):
        tracker.make("kcf")


@pytest.mark.parametrize("name, params, message", [
    ("htfoa", {"n_nby": 0}, r"HTFOAParams.n_nby must be in \[1, 1000\], got 0"),
    ("htfoa", {"xi_t": 1.5}, r"HTFOAParams.xi_t must be a whole number in \[2, 1000\]"),
    ("htfoa", {"n_nby": 5.5}, r"HTFOAParams.n_nby must be a whole number"),
    ("fof", {"n_features": 10.5}, r"FoFParams.n_features must be a whole number"),
    ("fof", {"n_features": 10, "min_features": 20}, r"min_features must be <= n_features"),
    ("msepf", {"n_particles": -3}, r"MSEPFParams.n_particles must be in \[1, 100000\], got -3"),
    ("htfoa", {"split_test": "maybe"}, r"split_test must be one of neighbourhood, literal"),
    ("camshift", {"colour": 3}, r"CamShiftParams has no parameter 'colour'"),
])
def test_invalid_parameters_name_the_argument_range_and_value(name, params, message):
    with pytest.raises(ValueError, match=message):
        tracker.make(name, **params)


@pytest.mark.parametrize("name", tracker.names())
def test_bad_frames_and_boxes_are_clear_errors(synthetic, name):
    frame, mask = synthetic.frame(200, 240)
    t = tracker.make(name)
    with pytest.raises(ValueError, match="call init"):
        t.update(frame)
    with pytest.raises(ValueError, match="box must lie inside the 640x480 frame"):
        t.init(frame, (600, 10, 80, 80))
    with pytest.raises(ValueError, match="box width and height must be >= 4 px"):
        t.init(frame, (100, 100, 0, 50))
    with pytest.raises(ValueError, match="box must be four numbers"):
        t.init(frame, (1, 2, 3))
    with pytest.raises(ValueError, match="dtype uint8"):
        t.init(frame.astype(np.float32), synthetic.box(mask))
    with pytest.raises(ValueError, match=r"shape \(H, W, 3\)"):
        t.init(frame[..., 0], synthetic.box(mask))
    t.init(frame, synthetic.box(mask))
    with pytest.raises(ValueError, match="frame size changed"):
        t.update(frame[:240])


@pytest.mark.parametrize("name", tracker.names())
def test_any_frame_size_works(name):
    """Portrait and small frames: parameters follow the start box."""
    rng = np.random.default_rng(3)
    frame = np.full((360, 200, 3), (60, 90, 140), np.uint8)
    patch = np.clip(np.array([200, 150, 120]) + rng.normal(0, 20, (60, 50, 3)), 0, 255)
    frame[150:210, 70:120] = patch.astype(np.uint8)
    t = tracker.make(name)
    t.init(frame, (70, 150, 50, 60))
    r = t.update(frame)
    assert abs(r.centroid[0] - 95) < 10 and abs(r.centroid[1] - 180) < 10
    assert r.points.dtype == np.float32 and r.points.shape[1] == 2
    assert r.groups.shape == (len(r.points),)
