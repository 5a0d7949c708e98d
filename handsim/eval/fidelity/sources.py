"""Where ``handtrack fidelity``'s clips come from: simulated scenarios and real clips on disk, each
as a stream of (RGB frame, hand box, face box) for :class:`~handsim.eval.fidelity.meter.ClipMeter`,
with both boxes made the same way for both: the hand's from its 21 keypoints, the face's by the
same face finder.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from handsim.eval.formats.landmarks_csv import keypoint_box
from tracker.face import FaceCascade


class FaceFinder:
    """Face boxes searched on every ``every``-th frame (:class:`FaceCascade`) and held
    between them."""

    def __init__(self, every: int = 10) -> None:
        self.cascade = FaceCascade()
        self.every, self.k, self.found = every, 0, None

    def __call__(self, frame: np.ndarray) -> np.ndarray | None:
        if self.k % self.every == 0:
            found = self.cascade.find(frame)
            self.found = found if found is not None else self.found
        self.k += 1
        return self.found


def sim_stream(scenario, on_info: Callable[[dict], None] | None = None
               ) -> Iterator[tuple[np.ndarray, object, object]]:
    """(frame, hand box, face box) of a simulated clip, each found as on the real clips: the
    hand box is its 21 keypoints' bounds (a real clip's truth is its landmarks' bounds, a little
    inside the silhouette), the face is the cascade's (:class:`FaceFinder`); ``on_info`` gets
    each frame's env info (for :class:`~handsim.eval.fidelity.two_hands.InfoHands`)."""
    from handsim.env import HandTrackingEnv
    from handsim.eval.formats.clip_writer import rollout

    env = HandTrackingEnv(scenario)
    faces = FaceFinder()
    for _, obs, info in rollout(env, env.scenario.seed):
        if on_info is not None:
            on_info(info)
        hand = keypoint_box(info["hand_keypoints"]) if info["hand_visible_fraction"] > 0 else None
        yield obs, hand, faces(obs)


def real_stream(source: str, truth_path: Path) -> Iterator[tuple[np.ndarray, object, object]]:
    """(frame, hand box, face box) of a real clip: the box from its truth, the face found."""
    from handsim.eval.formats.truth_csv import read_truth
    from tracker.live.sources import open_source

    truth = read_truth(truth_path)
    faces = FaceFinder()
    src = open_source(source)
    try:
        for k, frame in enumerate(src.frames()):
            box = truth.box[k] if k < len(truth) and truth.visible[k] > 0 else None
            yield frame, box, faces(frame)
    finally:
        src.close()


def real_clips(folder: Path) -> list[tuple[str, Path]]:
    """(source, truth file) of every real clip in ``folder``: a video with NAME.truth.csv
    beside it, or a frame folder with truth.csv or groundtruth_rect.txt inside."""
    out = []
    for p in sorted(folder.iterdir()):
        if p.is_dir():
            for name in ("truth.csv", "groundtruth_rect.txt"):
                if (p / name).is_file():
                    out.append((str(p), p / name))
                    break
        elif p.suffix.lower() in (".mp4", ".mov", ".avi", ".mkv", ".webm", ".m4v"):
            truth = p.with_name(p.stem + ".truth.csv")
            if truth.is_file():
                out.append((str(p), truth))
    return out
