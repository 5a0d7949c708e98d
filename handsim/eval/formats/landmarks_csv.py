"""Hand landmark files: one hand a frame (``NAME.landmarks.csv``, ``landmarks.csv`` in a frame
folder) or both (``NAME.hands.csv``), in MediaPipe's layout as the outside detector writes it.

A row holds ``file`` (an image of a folder) or ``frame``, ``detected``, then ``x0,y0 .. x20,y20``
[px]; a two-hand file adds ``hand``, each hand's identity (``A``, ``B``). Read here for the
twin, the fidelity measures and the scoring of a clip's crossings alike.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError

#: Landmark files looked for beside a video NAME.ext (or its truth), in this order.
LANDMARK_SUFFIXES = (".landmarks.csv", ".hands.csv")
#: The landmark file inside a frame folder.
FOLDER_LANDMARKS = "landmarks.csv"


def read_landmark_rows(path: Path) -> list[tuple[str, str, np.ndarray]]:
    """(image name or frame number, hand identity, (21, 2) keypoints) of every detected hand in
    ``path``; the identity is a two-hand file's ``hand`` column (``A``, ``B``), else ``""``."""
    cols = [f"{c}{i}" for i in range(21) for c in "xy"]
    try:
        with open(path, newline="") as fh:
            reader = csv.DictReader(fh)
            rows = list(reader)
        missing = [c for c in ("detected", *cols) if c not in (reader.fieldnames or ())]
        if missing:
            raise KeyError(f"no column {missing[0]}")
        return [(r.get("file") or r.get("frame", ""), r.get("hand") or "",
                 np.array([float(r[c]) for c in cols]).reshape(21, 2))
                for r in rows if r.get("detected") == "1"]
    except (OSError, KeyError, ValueError, TypeError, csv.Error) as exc:
        raise HandsimError(f"{path}: not a landmark file ({exc}); give CSVs with columns "
                           "detected,x0,y0,...,x20,y20") from None


def keypoint_box(keypoints: np.ndarray) -> np.ndarray:
    """(..., 4) x, y, w, h bounds of (..., 21, 2) keypoints [px]; NaN where they are NaN."""
    k = np.asarray(keypoints)
    lo, hi = k.min(axis=-2), k.max(axis=-2)
    return np.concatenate([lo, hi - lo], -1).astype(float)  # in the keypoints' own precision


def find_landmarks(source: str, truth_path: Path) -> Path | None:
    """The landmark file of a clip: ``NAME.landmarks.csv`` or ``NAME.hands.csv`` beside a video
    ``NAME.ext`` (or beside its truth ``NAME.truth.csv``), ``landmarks.csv`` inside a frame
    folder; None if there is none."""
    src = Path(source)
    if src.is_dir():
        found = src / FOLDER_LANDMARKS
        return found if found.is_file() else None
    truth = Path(truth_path)
    stems = [src.with_suffix("")]
    if truth.name.endswith(".truth.csv"):
        stems.append(truth.with_name(truth.name[: -len(".truth.csv")]))
    for stem in stems:
        for suffix in LANDMARK_SUFFIXES:
            found = stem.with_name(stem.name + suffix)
            if found.is_file():
                return found
    return None


def clip_landmarks(path: Path, count: int, names: list[str], truth_box: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray | None]:
    """(count, 21, 2) landmarks [px of the source] of the clip's hand, NaN where not found,
    and of the other hand where the file holds two identities (else None): a ``file`` key is
    the frame of that image among ``names``, else the key is the frame number; the clip's hand
    is the identity :func:`matching_hand` picks, the other the first of the rest."""
    where = {n: k for k, n in enumerate(names)}
    by_hand: dict[str, np.ndarray] = {}
    for key, hand, kp in read_landmark_rows(path):
        frame = where.get(key)
        if frame is None:
            try:
                frame = int(key)
            except ValueError:
                raise HandsimError(f"{path}: row {key!r} names no frame of the clip (a frame "
                                   "number, or an image of its folder)") from None
        if not 0 <= frame < count:
            raise HandsimError(f"{path}: frame {key} is outside the clip's {count} frames: "
                               "give the landmarks made for this clip")
        by_hand.setdefault(hand, np.full((count, 21, 2), np.nan))[frame] = kp
    if not by_hand:
        return np.full((count, 21, 2), np.nan), None
    mine = matching_hand(by_hand, truth_box)
    rest = sorted(set(by_hand) - {mine})
    return by_hand[mine], (by_hand[rest[0]] if rest else None)


def matching_hand(by_hand: dict[str, np.ndarray], truth_box: np.ndarray) -> str:
    """The identity whose landmarks' bounds lie nearest the truth ``box`` (median over the
    frames both have of the summed corner distances, in truth-box widths); the first identity
    when none shares a frame with the truth."""
    def mismatch(kp: np.ndarray) -> float:
        bounds = np.concatenate([np.min(kp, 1), np.max(kp, 1)], 1)
        truth = np.concatenate([truth_box[:, :2], truth_box[:, :2] + truth_box[:, 2:]], 1)
        d = np.abs(bounds - truth).sum(1) / truth_box[:, 2]
        d = d[np.isfinite(d)]
        return float(np.median(d)) if len(d) else np.inf
    names = sorted(by_hand)
    scores = [mismatch(by_hand[n]) for n in names]
    return names[int(np.argmin(scores))]
