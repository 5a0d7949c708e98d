"""A plate's geometry as the world needs it: the face over time, and which plate frame shows when.

A plate is a real clip of a person with no hand in view (:mod:`handsim.io.plate` reads it
and finds the face). The world takes from it only the face's box in each plate frame (640x480
coordinates), to aim the motions at the real face and to size and seat the arm; the plate is
resampled to the scenario's frame rate and played back and forth when shorter than the clip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: An adult hand (wrist crease to middle fingertip) is about as long as the face is high: on a
#: real seated webcam user (webcam_seated, open-hand frames) the hand is 1.08-1.25 times the
#: LBP cascade's face box height, median 1.09, with the hand a little before the face.
HAND_PER_FACE_BOX = 1.1
#: The face box is smoothed over this many seconds (the cascade's box jumps between its search
#: scales: 84-141 px on a still drawn face).
FACE_SMOOTH_S = 1.0


@dataclass(frozen=True)
class PlateTrack:
    """The face in every plate frame, (N, 4) float [x, y, w, h] px, the plate's rate, and where
    its key light comes from (degrees, counter-clockwise from the image's +x; 90: above)."""

    faces: np.ndarray
    fps: float
    light_deg: float

    @property
    def count(self) -> int:
        return len(self.faces)

    def face_at(self, frame: int, fps: float) -> np.ndarray:
        """The face box shown at scenario frame ``frame`` of a clip at ``fps``."""
        return self.faces[plate_index(frame, fps, self.fps, self.count)]

    def centres(self, frames: int, fps: float) -> np.ndarray:
        """(frames, 2) face centres [px] at each scenario frame."""
        f = self.faces[plate_indices(np.arange(frames), fps, self.fps, self.count)]
        return f[:, :2] + f[:, 2:] / 2

    @property
    def face_height_px(self) -> float:
        return float(np.median(self.faces[:, 3]))


def plate_indices(frames: np.ndarray, fps: float, plate_fps: float, count: int) -> np.ndarray:
    """The plate frames shown at scenario ``frames``: resampled from ``fps`` to the plate's
    rate (nearest frame), then played forward and back over the ``count`` frames."""
    frames = np.asarray(frames)
    if count <= 1:
        return np.zeros(frames.shape, np.intp)
    j = np.floor(frames * plate_fps / fps + 0.5).astype(np.intp)  # nearest, halves up
    period = 2 * (count - 1)
    j %= period
    return np.where(j < count, j, period - j)


def plate_index(frame: int, fps: float, plate_fps: float, count: int) -> int:
    """:func:`plate_indices` of one frame."""
    return int(plate_indices(np.array([frame]), fps, plate_fps, count)[0])


def smooth_faces(boxes: np.ndarray, fps: float) -> np.ndarray:
    """(N, 4) boxes with NaN rows (no face found) filled from their neighbours and smoothed
    with a moving median then a moving mean over ``FACE_SMOOTH_S``; all-NaN stays all-NaN."""
    boxes = np.asarray(boxes, np.float64)
    found = np.isfinite(boxes).all(1)
    if not found.any():
        return boxes.copy()
    k = np.arange(len(boxes))
    filled = np.stack([np.interp(k, k[found], boxes[found, c]) for c in range(4)], 1)
    half = max(int(round(FACE_SMOOTH_S * fps / 2)), 0)
    if half == 0 or len(boxes) < 3:
        return filled
    padded = np.pad(filled, ((half, half), (0, 0)), mode="edge")
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1, axis=0)
    med = np.median(windows, axis=-1)
    padded = np.pad(med, ((half, half), (0, 0)), mode="edge")
    return np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1, axis=0).mean(-1)


def seated_shoulder(face: np.ndarray, shoulder_offset: np.ndarray, body_scale: float,
                    height: int) -> np.ndarray:
    """Where a seated user's arm enters [px]: the body model's shoulder below ``face`` (centre),
    pushed down to the frame's bottom edge when the model puts it inside the frame (a webcam
    user's shoulders are at or below its bottom edge; the plate shows the real ones)."""
    x, y = np.asarray(face) + np.asarray(shoulder_offset) * body_scale
    return np.array([x, max(y, float(height))])
