"""The guided flock: the default tracker; per-frame loss and re-detection; straggler groups;
fast motion; colour that follows the light; a second hand passing; the face as an obstacle."""

from __future__ import annotations

import numpy as np
from helpers import DISTRACTOR, START_BOX  # the HTFOA split clip

import tracker
from tracker import face
from tracker.api import Tracker


def _run(synthetic, path, skins=None, other=None, distractor=None, **params):
    """Results, true centres and hand masks along ``path``; ``skins`` a colour per frame,
    ``other`` a second hand's path (drawn behind the tracked one), ``distractor`` a still skin
    patch (x0, y0, x1, y1)."""
    t = tracker.make("guided", **params)
    out = []
    for k, c in enumerate(path):
        frame, mask = synthetic.frame(*c, distractor=distractor,
                                      skin=None if skins is None else skins[k])
        if other is not None:
            second, second_mask = synthetic.frame(*other[k])
            behind = second_mask & ~mask
            frame[behind] = second[behind]
        if k == 0:
            t.init(frame, synthetic.box(mask))
            continue
        r = t.update(frame)
        ys, xs = np.nonzero(mask)
        out.append((r, np.array([xs.mean(), ys.mean()]) if len(xs) else None, mask))
    return out


def _on_hand(r, mask) -> bool:
    x, y = (int(round(v)) for v in r.centroid)
    return 0 <= x < mask.shape[1] and 0 <= y < mask.shape[0] and bool(mask[y, x])


def test_guided_is_the_default_tracker_and_first_in_the_bench():
    assert tracker.DEFAULT == "guided" == tracker.BENCH[0]
    assert tracker.BENCH[1:] == tracker.PUBLISHED
    assert isinstance(tracker.make(tracker.DEFAULT), Tracker)


def test_lost_is_per_frame_and_the_hand_is_found_again_where_it_comes_back(synthetic):
    out_left = [(200 - 10 * k, 300) for k in range(30)]       # leaves by the left edge
    away = [(-200, 300)] * 20                                  # out of view
    back = [(700 - 5 * k, 200) for k in range(50)]             # comes in by the right edge
    results = _run(synthetic, out_left + away + back)
    lost = [r.lost for r, _, _ in results]
    assert not any(lost[:10])                          # not lost while fully in view
    assert all(lost[32:48])                             # lost while the hand is away
    half_in = 49 + 12                                   # its centre crosses the edge
    found = next(k for k in range(49, len(results)) if not lost[k])
    # found as it comes in: once its blob, cut by the edge, is a fifth of a hand further in
    # than when first seen (5 px a frame: about 0.3 s after its centre crossed the edge)
    assert half_in - 4 <= found <= half_in + 10
    assert all(_on_hand(r, m) and not r.lost for r, _, m in results[found + 1:])


def test_a_hand_that_leaves_past_a_skin_coloured_chair_is_not_tracked_on_the_chair(synthetic):
    # webcam_seated: the hand goes down out of the frame beside an orange chair at the bottom
    # edge, stays away, comes back up. The still chair is never taken for the hand.
    chair = (170, 380, 240, 480)  # beside the exit, as on webcam_seated
    down = [(300, 240 + 15 * k) for k in range(20)]            # out by the bottom edge
    away = [(300, 700)] * 40
    up = [(330, 620 - 12 * k) for k in range(30)]              # back up, beside the chair
    results = _run(synthetic, down + away + up, distractor=chair)
    lost = [r.lost for r, _, _ in results]
    on = [mask.any() and _on_hand(r, mask) for r, _, mask in results]
    assert all(lost[25:59])                              # away: lost, not "on the chair"
    back = 59 + 20                                       # the hand is wholly in view again
    assert all(on[back:]) and not any(lost[back:])


def test_a_group_caught_on_a_still_face_does_not_drag_the_output(synthetic):
    t = tracker.make("guided")
    frame, _ = synthetic.frame(260, 240, DISTRACTOR)
    t.init(frame, START_BOX)
    for k in range(1, 60):
        frame, mask = synthetic.frame(260 - 4 * k, 240, DISTRACTOR)
        r = t.update(frame)
        if k >= 10:
            assert _on_hand(r, mask), k
    assert (r.points[:, 0] < DISTRACTOR[0]).mean() > 0.9   # the caught features re-seeded


def test_fast_motion_is_followed(synthetic):
    # Up to 30 px a frame (a third of the hand's width) and back: LK starts at the predicted
    # displacement.
    path, x = [], 100.0
    for k in range(60):
        x += 30 * np.sin(np.pi * k / 30) ** 2 * (1 if k < 30 else -1)
        path.append((x, 260))
    results = _run(synthetic, path)
    assert all(_on_hand(r, m) and not r.lost for r, _, m in results)


def test_the_colour_model_follows_a_white_balance_drift(synthetic):
    # The skin drifts from pink to yellow-green over 120 frames; the hand moves slowly.
    start, end = np.array([205, 150, 120.0]), np.array([160, 175, 80.0])
    skins = [start + (end - start) * min(k / 120, 1) for k in range(160)]
    path = [(220 + 150 * np.sin(k / 25), 260) for k in range(160)]
    adaptive = _run(synthetic, path, skins)
    assert all(_on_hand(r, m) for r, _, m in adaptive)
    frozen = _run(synthetic, path[:40], skins[:40], learn_rate=0.0)  # it fails early
    assert sum(_on_hand(r, m) and not r.lost for r, _, m in frozen) < len(frozen)


def test_a_second_hand_passing_does_not_take_the_track(synthetic):
    tracked = [(200 + 0.5 * k, 300) for k in range(80)]
    passing = [(560 - 9 * k, 175) for k in range(80)]          # crosses just above it
    results = _run(synthetic, tracked, other=passing)
    assert all(_on_hand(r, m) for r, _, m in results)



class _Cascade:
    """A face cascade that always finds ``box`` (the synthetic frames hold no drawn face)."""

    def __init__(self, box) -> None:
        self.box = box

    def find(self, frame, near=None, everywhere=True, width=None):
        return None if self.box is None else np.array(self.box, float)


def test_a_lost_hand_is_not_found_again_on_the_still_face(synthetic, monkeypatch):
    # A face-sized still skin patch beside a hand that vanishes (hidden) and comes back.
    # Re-detection takes still skin of the hand's size; the face is an obstacle: its still
    # skin weighs nothing, so the track waits for the hand instead of taking the face.
    patch = (330, 60, 470, 240)
    cascade_box = (330, 60, 140, 180)  # the cascade's box on the patch
    path = [(200, 300)] * 10 + [(-1000, -1000)] * 30 + [(200, 300)] * 10

    def run(box):
        monkeypatch.setattr(face, "FaceCascade", lambda: _Cascade(box))
        return _run(synthetic, path, distractor=patch)

    with_face = run(cascade_box)
    assert all(r.lost for r, _, _ in with_face[10:39])
    assert all(_on_hand(r, m) and not r.lost for r, _, m in with_face[-5:])
    # Without the face known, the same patch is taken for the hand.
    unknown = run(None)
    x0, y0, x1, y1 = patch
    assert any(not r.lost and x0 <= r.centroid[0] < x1 and y0 <= r.centroid[1] < y1
               for r, _, _ in unknown[10:39])


def test_after_the_hand_left_the_frame_still_skin_nearby_is_not_found_as_it(synthetic):
    # Re-detection takes still skin; out of the frame only a hand coming in through the edge
    # ends the loss. A skin-coloured patch two hand widths from the exit stays a patch.
    patch = (420, 300, 500, 380)
    path = [(300, 240 + 15 * k) for k in range(20)] + [(300, 700)] * 40
    lost = [r.lost for r, _, _ in _run(synthetic, path, distractor=patch)]
    assert all(lost[25:])
