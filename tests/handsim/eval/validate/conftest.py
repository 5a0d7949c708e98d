"""A tiny real-looking clip written with OpenCV, and a stand-in twin that replays its truth, so
``handtrack validate`` runs end to end in seconds."""

from __future__ import annotations

import csv
from pathlib import Path

import cv2
import numpy as np
import pytest

#: The clip: 640x480 (the fit is the identity), FRAMES frames; a skin-coloured blob moves right
#: JUMP_AT frames, then jumps JUMP_PX to the left (where trackers lose it); the truth sees no
#: hand in the last UNSEEN frames.
FRAMES, JUMP_AT, JUMP_PX, UNSEEN = 40, 24, -260, 4
BLOB_W, BLOB_H, STEP_PX = 70, 90, 5
SKIN_BGR = (120, 150, 205)


def blob_boxes() -> np.ndarray:
    """(FRAMES, 4) the blob's box x, y, w, h [px] in each frame."""
    x = 300 + STEP_PX * np.arange(FRAMES) + np.where(np.arange(FRAMES) >= JUMP_AT, JUMP_PX, 0)
    return np.stack([x, np.full(FRAMES, 200), np.full(FRAMES, BLOB_W),
                     np.full(FRAMES, BLOB_H)], 1).astype(float)


def write_clip(folder: Path, name: str = "blob", rows: int = FRAMES) -> Path:
    """``folder/name.mp4`` and ``name.truth.csv`` (``rows`` rows); the video's path."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(7)
    room = cv2.GaussianBlur(rng.integers(40, 120, (480, 640, 3), dtype=np.uint8), (0, 0), 3)
    video = folder / f"{name}.mp4"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (640, 480))
    boxes = blob_boxes()
    for x, y, w, h in boxes:
        frame = room.copy()
        centre = (int(x + w / 2), int(y + h / 2))
        cv2.ellipse(frame, centre, (int(w / 2), int(h / 2)), 0, 0, 360, SKIN_BGR, -1)
        writer.write(frame)
    writer.release()
    with open(folder / f"{name}.truth.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["frame", "cx", "cy", "x", "y", "w", "h", "visible"])
        for k, (x, y, w, h) in enumerate(boxes[:rows]):
            if k >= FRAMES - UNSEEN:
                out.writerow([k, "", "", "", "", "", "", 0])
            else:
                out.writerow([k, x + w / 2, y + h / 2, x, y, w, h, 1])
    return video


@pytest.fixture
def real_dir(tmp_path) -> Path:
    """A folder of real clips: ``blob.mp4`` with its truth, and a frame-less note beside."""
    folder = tmp_path / "real"
    write_clip(folder)
    (folder / "notes.txt").write_text("not a clip\n")
    return folder


def stand_in_twin(clip, plate_frames=None, plate_dir=None):
    """A replay of the clip's truth centroids (held through the frames without truth), the hand
    sized 1.3 x the median truth box height, in a room without a user."""
    from handsim.eval.twin.make import Twin

    c = np.asarray(clip.centroid, float)
    seen = np.isfinite(c).all(1)
    k = np.arange(len(c))
    path = np.stack([np.interp(k, k[seen], c[seen, i]) for i in (0, 1)], 1)
    height = float(np.median(clip.box[seen, 3]))
    scenario = {"frames": len(c), "seed": 1, "person": "wei",
                "scene": {"hand_length_px": 1.3 * height, "face": False},
                "motion": {"kind": "replay", "path": path.round(2).tolist()}}
    return Twin(clip.name, scenario, ("a stand-in twin: the truth's centroids replayed",))


@pytest.fixture
def twin_calls(monkeypatch) -> list[str]:
    """``make_twin`` replaced by :func:`stand_in_twin`; the names of the clips it was made for."""
    from handsim.eval.twin import make

    calls: list[str] = []

    def fake(clip, plate_frames=None, plate_dir=None):
        calls.append(clip.name)
        return stand_in_twin(clip, plate_frames, plate_dir)

    monkeypatch.setattr(make, "make_twin", fake)
    return calls
