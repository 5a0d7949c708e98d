"""Ground-truth files of clips: our CSV (written and read) and OTB's ``groundtruth_rect.txt``.

Our CSV (as ``handtrack render`` writes it): a header ``frame,cx,cy,x,y,w,h,visible`` and one
row per frame: the hand centroid [px], its box [px] and its visible fraction, position fields
empty where the hand is not visible. The scorer reads the same format for real clips. OTB: one
``x,y,w,h`` box a line, separated by commas, tabs or spaces; the centroid is the box centre, and
a box of zero or NaN size marks a frame without the target. Errors name the file and the line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError

TRUTH_HEADER = ("frame", "cx", "cy", "x", "y", "w", "h", "visible")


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
    lines = path.read_text().splitlines()
    if not lines:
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
        rows.append(values)
    a = np.array(rows, float).reshape(-1, len(TRUTH_HEADER))
    return Truth(a[:, 1:3], a[:, 3:7], np.nan_to_num(a[:, 7]))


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
    return [str(frame), f"{c[0]:.2f}", f"{c[1]:.2f}", *(str(int(v)) for v in b), f"{vis:.6g}"]
