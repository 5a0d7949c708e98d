"""A real clip read into the simulator's frame: its truth and landmarks land where its pixels
land after the same fit to 640x480, whatever the source's size; bad inputs are one line."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from handsim.errors import HandsimError
from handsim.eval.formats.landmarks_csv import find_landmarks
from handsim.eval.twin.clip import (
    fit_transform,
    map_boxes,
    map_points,
    read_clip,
    share_inside,
)
from handsim.io.video import fit_frame

LM_HEADER = "frame,detected,handedness,score," + ",".join(f"x{k},y{k}" for k in range(21))


@pytest.mark.parametrize("size", [(480, 852), (1280, 720), (640, 426), (960, 540), (320, 240)])
def test_a_point_maps_where_fit_frame_puts_its_pixels(size):
    w, h = size
    for x, y in ((0.3 * w, 0.4 * h), (0.7 * w, 0.55 * h)):
        img = np.zeros((h, w, 3), np.uint8)
        x0, y0 = int(x), int(y)
        img[y0 - 4:y0 + 5, x0 - 4:x0 + 5] = 255  # a 9x9 block centred on pixel (x0, y0)
        out = fit_frame(img)[..., 0].astype(float)
        yy, xx = np.mgrid[:out.shape[0], :out.shape[1]]
        seen = np.array([(xx * out).sum(), (yy * out).sum()]) / out.sum() + 0.5
        assert np.hypot(*(seen - map_points(np.array([x0 + 0.5, y0 + 0.5]), size))) < 0.6


def test_a_portrait_frame_is_scaled_to_the_width_and_cropped_about_its_middle():
    sx, sy, x0, y0 = fit_transform(480, 852)
    assert sx == pytest.approx(640 / 480) and sy == pytest.approx(1136 / 852)
    assert (x0, y0) == (0.0, (1136 - 480) // 2)
    box = map_boxes(np.array([[0.0, 0.0, 480.0, 852.0]]), (480, 852))
    assert np.allclose(box, [[0, -328, 640, 1136]])


def test_the_share_of_a_box_inside_the_frame():
    boxes = np.array([[10, 10, 100, 100], [-50, 0, 100, 100], [700, 0, 10, 10],
                      [np.nan] * 4], float)
    assert share_inside(boxes).tolist() == [1.0, 0.5, 0.0, 0.0]


def _write_video(path, size, frames=12, fps=25.0):
    """A clip of a white square moving right; returns its boxes (x, y, w, h) [source px]."""
    w, h = size
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
    boxes = []
    for k in range(frames):
        img = np.full((h, w, 3), 40, np.uint8)
        x, y, s = int(0.2 * w) + 12 * k, int(0.3 * h), int(0.2 * h)
        img[y:y + s, x:x + s] = 255
        writer.write(img)
        boxes.append((x, y, s, s))
    writer.release()
    return np.array(boxes, float)


def _truth(path, boxes, visible=None):
    rows = ["frame,cx,cy,x,y,w,h,visible"]
    for k, (x, y, w, h) in enumerate(boxes):
        if visible is not None and not visible[k]:
            rows.append(f"{k},,,,,,,0")
        else:
            rows.append(f"{k},{x + w / 2},{y + h / 2},{x},{y},{w},{h},1")
    path.write_text("\n".join(rows) + "\n")


def _square_landmarks(box):
    """(21, 2) points spread over a box: the wrist at its bottom middle, the rest on a grid."""
    x, y, w, h = box
    grid = [(x + w * (0.1 + 0.2 * (i % 5)), y + h * (0.1 + 0.2 * (i // 5))) for i in range(20)]
    return np.array([(x + w / 2, y + h), *grid])


def _landmark_file(path, boxes, hands=None):
    if hands is None:
        rows = [LM_HEADER] + [f"{k},1,Left,0.9," + ",".join(f"{v:.2f}" for v in
                              _square_landmarks(b).ravel()) for k, b in enumerate(boxes)]
    else:
        rows = ["frame,hand,detected,score," + ",".join(f"x{k},y{k}" for k in range(21))]
        for k, b in enumerate(boxes):
            for name, shift in hands.items():
                kp = _square_landmarks(b) + shift
                rows.append(f"{k},{name},1,0.9," + ",".join(f"{v:.2f}" for v in kp.ravel()))
    path.write_text("\n".join(rows) + "\n")


def test_a_wide_video_its_truth_and_landmarks_share_the_fitted_frame(tmp_path):
    size = (960, 540)
    video = tmp_path / "wide.mp4"
    boxes = _write_video(video, size)
    _truth(tmp_path / "wide.truth.csv", boxes)
    _landmark_file(tmp_path / "wide.landmarks.csv", boxes)
    found = find_landmarks(str(video), tmp_path / "wide.truth.csv")
    assert found == tmp_path / "wide.landmarks.csv"
    clip = read_clip(str(video), tmp_path / "wide.truth.csv", found)
    assert (clip.name, len(clip), clip.fps) == ("wide", 12, 25.0)
    assert all(f.shape == (480, 640, 3) and f.dtype == np.uint8 for f in clip.frames)
    for k in (0, 11):
        bright = np.argwhere(clip.frames[k][..., 0] > 150)
        (y0, x0), (y1, x1) = bright.min(0), bright.max(0) + 1
        assert np.allclose(clip.box[k], [x0, y0, x1 - x0, y1 - y0], atol=2.0)
        assert np.allclose(clip.landmarks[k, 0], [(x0 + x1) / 2, y1], atol=2.0)
    assert np.all(clip.visible == 1.0)


def test_of_two_hands_the_one_matching_the_truth_box_is_the_clips(tmp_path):
    video = tmp_path / "two.mp4"
    boxes = _write_video(video, (640, 480), frames=6)
    _truth(tmp_path / "two.truth.csv", boxes)
    _landmark_file(tmp_path / "two.hands.csv", boxes, hands={"A": (200.0, 0.0), "B": (0.0, 0.0)})
    lm_path = find_landmarks(str(video), tmp_path / "two.truth.csv")
    assert lm_path.name == "two.hands.csv"
    clip = read_clip(str(video), tmp_path / "two.truth.csv", lm_path)
    assert np.allclose(clip.landmarks[:, 0, 0], boxes[:, 0] + boxes[:, 2] / 2, atol=0.01)


def test_a_frame_folder_names_its_landmarks_by_image(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    boxes = np.array([[400 + 10 * k, 200, 80, 80] for k in range(5)], float)
    for k in range(5):
        img = np.zeros((540, 960, 3), np.uint8)
        cv2.imwrite(str(folder / f"{k + 1:06d}.png"), img)
    _truth(folder / "truth.csv", boxes, visible=[0, 1, 1, 1, 0])
    rows = ["file,detected,handedness,score," + ",".join(f"x{k},y{k}" for k in range(21))]
    for k in range(5):
        if k in (1, 3):
            kp = _square_landmarks(boxes[k])
            rows.append(f"{k + 1:06d}.png,1,Left,0.9," + ",".join(f"{v}" for v in kp.ravel()))
        else:
            rows.append(f"{k + 1:06d}.png,0,,," + "," * 41)
    (folder / "landmarks.csv").write_text("\n".join(rows) + "\n")
    assert find_landmarks(str(folder), folder / "truth.csv") == folder / "landmarks.csv"
    clip = read_clip(str(folder), folder / "truth.csv", folder / "landmarks.csv")
    known = np.isfinite(clip.landmarks).all((1, 2))
    assert known.tolist() == [False, True, False, True, False]
    assert clip.visible.tolist() == [0, 1, 1, 1, 0] and np.isnan(clip.box[0]).all()
    assert np.allclose(clip.landmarks[1, 0], map_points(np.array([450.0, 280.0]), (960, 540)))


def test_a_truth_of_another_length_is_one_line(tmp_path):
    video = tmp_path / "c.mp4"
    boxes = _write_video(video, (640, 480), frames=6)
    _truth(tmp_path / "c.truth.csv", boxes[:5])
    with pytest.raises(HandsimError, match="has 5 rows but .* has 6 frames"):
        read_clip(str(video), tmp_path / "c.truth.csv")


def test_landmarks_of_frames_the_clip_does_not_have_are_one_line(tmp_path):
    video = tmp_path / "c.mp4"
    boxes = _write_video(video, (640, 480), frames=4)
    _truth(tmp_path / "c.truth.csv", boxes)
    _landmark_file(tmp_path / "c.landmarks.csv", np.vstack([boxes, boxes]))
    with pytest.raises(HandsimError, match="frame 4 is outside the clip's 4 frames"):
        read_clip(str(video), tmp_path / "c.truth.csv", tmp_path / "c.landmarks.csv")


def test_a_missing_or_unreadable_clip_is_one_line(tmp_path):
    (tmp_path / "t.csv").write_text("frame,cx,cy,x,y,w,h,visible\n0,,,,,,,0\n")
    with pytest.raises(HandsimError, match="does not exist"):
        read_clip(str(tmp_path / "none.mp4"), tmp_path / "t.csv")
    (tmp_path / "bad.mp4").write_text("not a video")
    with pytest.raises(HandsimError, match="bad.mp4") as err:
        read_clip(str(tmp_path / "bad.mp4"), tmp_path / "t.csv")
    assert "\n" not in str(err.value)
    assert find_landmarks(str(tmp_path / "bad.mp4"), tmp_path / "t.csv") is None
