"""The face a tracker keeps: searched every second or so, held while a hand hides it."""

from __future__ import annotations

import numpy as np

from tracker import face

FACE = np.array([300.0, 100.0, 100.0, 100.0])
FRAME = np.zeros((480, 640, 3), np.uint8)


class Scripted:
    """A cascade that finds what it is told, search by search, and records each search."""

    def __init__(self, answers) -> None:
        self.answers, self.calls = list(answers), []

    def find(self, frame, near=None, everywhere=True, width=None):
        self.calls.append(("near", tuple(near)) if near is not None else ("whole", width))
        return self.answers.pop(0)


def test_the_face_is_searched_every_few_frames_and_held_between_searches():
    cascade = Scripted([FACE, FACE + 5])
    watch = face.FaceWatch(every=10, hold=2, whole_every=50, cascade=cascade)
    assert np.array_equal(watch.start(FRAME), FACE)
    boxes = [watch.update(FRAME) for _ in range(10)]
    assert len(cascade.calls) == 2                       # the start, then frame 10 only
    assert all(np.array_equal(b, FACE) for b in boxes[:9])
    assert np.array_equal(boxes[9], FACE + 5)
    # The start searches the whole frame at the watch's width, later searches around the face.
    assert cascade.calls == [("whole", face.WATCH_WIDTH), ("near", tuple(FACE))]


def test_a_face_the_cascade_misses_is_held_then_dropped_and_searched_everywhere_less_often():
    cascade = Scripted([FACE, None, None, None, None, FACE])
    watch = face.FaceWatch(every=1, hold=2, whole_every=4, cascade=cascade)
    watch.start(FRAME)
    held = [watch.update(FRAME) for _ in range(3)]
    assert np.array_equal(held[0], FACE) and np.array_equal(held[1], FACE)  # a hand over it
    assert held[2] is None                                                  # gone
    for _ in range(5):                                  # frames 4-8: searched at frames 4, 8
        watch.update(FRAME)
    assert len(cascade.calls) == 6
    assert [c[0] for c in cascade.calls[-2:]] == ["whole", "whole"]  # no face known
    assert np.array_equal(watch.box, FACE)


def test_the_face_region_grows_the_cascade_box_and_tells_points_inside():
    region = face.face_region(FACE, 0.15)
    assert np.allclose(region, [285, 85, 415, 215])
    pts = np.array([[290.0, 90.0], [420.0, 150.0], [350.0, 214.0]])
    assert face.inside(pts, region).tolist() == [True, False, True]
    assert not face.inside(pts, None).any()
