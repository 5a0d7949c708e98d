"""Ground-truth files of clips: our CSV (written and read) and OTB's ``groundtruth_rect.txt``.

Our CSV (as ``handtrack render`` writes it): a header ``frame,cx,cy,x,y,w,h,visible`` and one
row per frame: the hand centroid [px], its box [px] and its visible fraction, position fields
empty where the hand is not visible. The scorer reads the same format for real clips. OTB: one
``x,y,w,h`` box a line, separated by commas, tabs or spaces; the centroid is the box centre, and
a box of zero or NaN size marks a frame without the target. In both, a row without a usable
box (empty, NaN, zero size, or ``visible`` 0) is a gap in the truth: that frame is not judged.
Errors name the file and the line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError

TRUTH_HEADER = ("frame", "cx", "cy", "x", "y", "w", "h", "visible")
#: The keypoint CSV (``handtrack render --keypoints``): per frame the 21 hand keypoints in
#: MediaPipe's order, x and y [px] and v (1: inside the frame and not covered by the hand).
KEYPOINT_HEADER = ("frame", *(f"{c}{k}" for k in range(21) for c in ("x", "y", "v")))


@dataclass(frozen=True)
class Truth:
    """Per-frame truth: centroid (N, 2), box (N, 4) [px] (NaN where absent), visible (N,)."""

    centroid: np.ndarray
    box: np.ndarray
    visible: np.ndarray

    def __len__(self) -> int:
        return len(self.visible)


def _number(text: str, where: str) -> float:
    if text.strip() == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise HandsimError(f"{where}: {text!r} is not a number") from None


def read_truth(path: Path) -> Truth:
    """Read ``path`` in our CSV format (by its header) or OTB's."""
    path = Path(path)
    if not path.is_file():
        raise HandsimError(f"truth file {path} does not exist")
    try:
        lines = path.read_bytes().decode("utf-8-sig").splitlines()
    except UnicodeDecodeError:
        raise HandsimError(f"truth file {path} is not a text file (not UTF-8); give our CSV or "
                           "OTB's groundtruth_rect.txt") from None
    if not any(line.strip() for line in lines):
        raise HandsimError(f"truth file {path} is empty")
    if lines[0].strip().split(",")[0] == "frame":
        return _ours(path, lines)
    return _otb(path, lines)


def _ours(path: Path, lines: list[str]) -> Truth:
    header = tuple(c.strip() for c in lines[0].split(","))
    if header != TRUTH_HEADER:
        raise HandsimError(f"{path} line 1: header must be {','.join(TRUTH_HEADER)}")
    rows = []
    for i, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        where = f"{path} line {i}"
        if len(cells) != len(TRUTH_HEADER):
            raise HandsimError(f"{where}: expected {len(TRUTH_HEADER)} fields "
                               f"({','.join(TRUTH_HEADER)}), got {len(cells)}")
        values = [_number(c, where) for c in cells]
        if values[0] != len(rows):
            raise HandsimError(f"{where}: frame {cells[0]} out of order, expected {len(rows)}")
        if not 0 <= values[7] <= 1:
            raise HandsimError(f"{where}: visible must be a fraction from 0 to 1 (0: no hand), "
                               f"got {cells[7].strip()!r}")
        rows.append(values)
    if not rows:
        raise HandsimError(f"truth file {path} has a header but no rows")
    a = np.array(rows, float).reshape(-1, len(TRUTH_HEADER))
    box, centroid = a[:, 3:7], a[:, 1:3]
    # A row without a usable box is a gap in the truth (the frame is not judged), not an error.
    present = (a[:, 7] > 0) & np.isfinite(box).all(1) & (box[:, 2] > 0) & (box[:, 3] > 0)
    centroid = np.where(np.isfinite(centroid), centroid, box[:, :2] + box[:, 2:] / 2)
    box[~present], centroid[~present] = np.nan, np.nan
    return Truth(centroid, box, np.where(present, a[:, 7], 0.0))


def _otb(path: Path, lines: list[str]) -> Truth:
    boxes = []
    for i, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        parts = [p for p in re.split(r"[,\s]+", line.strip()) if p]
        where = f"{path} line {i}"
        if len(parts) != 4:
            raise HandsimError(f"{where}: expected 4 numbers x,y,w,h, got {line.strip()!r}")
        boxes.append([_number(p, where) for p in parts])
    if not boxes:
        raise HandsimError(f"truth file {path} has no boxes")
    b = np.array(boxes, float).reshape(-1, 4)
    present = np.isfinite(b).all(1) & (b[:, 2] > 0) & (b[:, 3] > 0)
    b[~present] = np.nan
    centre = b[:, :2] + b[:, 2:] / 2
    return Truth(centre, b, present.astype(float))


def truth_row(frame: int, info: dict) -> list[str]:
    c, b, vis = info["hand_centroid"], info["hand_bbox"], info["hand_visible_fraction"]
    if vis <= 0 or not np.all(np.isfinite(c)):
        return [str(frame), "", "", "", "", "", "", "0"]
    # Six significant digits: a fraction just under 1 must not print as 1 (fully visible).
    return [str(frame), f"{c[0]:.6f}", f"{c[1]:.6f}", *(str(int(v)) for v in b), f"{vis:.6g}"]


def keypoint_row(frame: int, info: dict) -> list[str]:
    kp, vis = info["hand_keypoints"], info["hand_keypoints_visible"]
    return [str(frame), *(f"{v}" for (x, y), seen in zip(kp, vis, strict=True)
                          for v in (f"{x:.2f}", f"{y:.2f}", int(seen)))]
