"""Two-hand landmark files (``NAME.hands.csv``): both of the user's hands, frame by frame.

The layout of the real two-hand clips (``frame,hand,detected,score,x0,y0,...,x20,y20``; two
rows a frame, ``hand`` ``A`` then ``B``; the 21 landmarks in MediaPipe's order [px]; empty
fields where ``detected`` is 0), so simulated and real clips are read alike. In a rendered clip
``A`` is the user's right hand (the image's left at rest) and ``B`` the left; ``detected`` is 1
where at least FOUND_SHARE of that hand's keypoints are visible, and ``score`` is its visible
fraction. ``handtrack render``
writes one beside the truth CSV whenever the scenario shows the other hand.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

HANDS_HEADER = ("frame", "hand", "detected", "score",
                *(f"{c}{k}" for k in range(21) for c in ("x", "y")))
#: The hands' names, the user's right hand first.
HAND_IDS = ("A", "B")
#: [share of the 21 keypoints] a simulated hand counts as found (``detected``) where at least
#: this share of its keypoints is visible: a detector finds a hand when most of it shows (the
#: real clips' hands resting partly out of view at the bottom edge are never found).
FOUND_SHARE = 0.5


def hands_path(truth: Path) -> Path:
    """Where the two-hand file goes beside a truth CSV: ``X.truth.csv`` or ``X.csv`` gives
    ``X.hands.csv``."""
    name = truth.name
    stem = name[:-len(".truth.csv")] if name.endswith(".truth.csv") else truth.stem
    return truth.with_name(f"{stem}.hands.csv")


def hands_rows(frame: int, info: dict, target: str) -> list[list[str]]:
    """The two rows of ``frame`` from an env's ``info``; ``target`` is the scenario's
    ``scene.target`` (``"right"``: the target is ``A``)."""
    mine, other = (_row(frame, info[f"{p}keypoints"], info[f"{p}keypoints_visible"],
                        info[f"{p}visible_fraction"]) for p in ("hand_", "other_hand_"))
    right, left = (mine, other) if target == "right" else (other, mine)
    return [[row[0], hand, *row[1:]] for hand, row in zip(HAND_IDS, (right, left), strict=True)]


def _row(frame: int, keypoints: np.ndarray, seen: np.ndarray, visible: float) -> list[str]:
    if np.mean(seen) < FOUND_SHARE or not np.all(np.isfinite(keypoints)):
        return [str(frame), "0", "", *([""] * 42)]
    return [str(frame), "1", f"{visible:.6g}", *(f"{v:.2f}" for v in np.ravel(keypoints))]
