"""Tracker speed: median ms per 640x480 frame of each tracker, beside the LK floor.

    python benchmarks/tracker_speed.py [--json] [--scenario quick/001] [--repeats 5]

Every tracker runs over the same handsim clip (rendered once, >= 300 frames), from the true
hand box of the first frame, ``--repeats`` times; the figure is the median of the per-run
means. A tracker that reports itself lost is started again from the true box of that frame
(start included in the time), so that every frame is a frame of real tracking work. The
floor, measured in the same run: one ``cv2.calcOpticalFlowPyrLK`` call per frame for 50
points with HandVu's settings on the full grey frames (conversion not counted). With ``--json``
the last line is ``{"ms_per_frame": {...}, "lk_floor_ms": ...}``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import cv2
import numpy as np

import tracker
from handsim.env import HandTrackingEnv
from tracker.klt import LKSettings


def clip(scenario: str) -> tuple[list[np.ndarray], list[tuple[int, ...]]]:
    """The frames and the true hand boxes (None where the hand is not fully visible)."""
    env = HandTrackingEnv(scenario)
    obs, info = env.reset(seed=env.scenario.seed)
    frames, boxes = [obs], [tuple(int(v) for v in info["hand_bbox"])]
    for _ in range(env.scenario.frames - 1):
        obs, _, _, _, info = env.step(np.array([320, 240], np.float32))
        frames.append(obs)
        boxes.append(tuple(int(v) for v in info["hand_bbox"])
                     if info["hand_visible_fraction"] == 1.0 else None)
    return frames, boxes


def run_tracker(name: str, frames: list[np.ndarray], boxes) -> float:
    t = tracker.make(name)
    t.init(frames[0], boxes[0])
    start = time.perf_counter()
    for f, box in zip(frames[1:], boxes[1:], strict=True):
        if t.update(f).lost and box is not None:
            t.init(f, box)
    return (time.perf_counter() - start) / (len(frames) - 1) * 1e3


def lk_floor(frames: list[np.ndarray], box) -> float:
    lk = LKSettings()
    grays = [cv2.cvtColor(f, cv2.COLOR_RGB2GRAY) for f in frames]
    x, y, w, h = box
    rng = np.random.default_rng(0)
    pts = (rng.uniform((x, y), (x + w, y + h), (50, 2))).astype(np.float32).reshape(-1, 1, 2)
    start = time.perf_counter()
    for a, b in zip(grays[:-1], grays[1:], strict=True):
        cv2.calcOpticalFlowPyrLK(a, b, pts, None, winSize=(lk.win, lk.win), maxLevel=lk.levels,
                                 criteria=lk.criteria)
    return (time.perf_counter() - start) / (len(grays) - 1) * 1e3


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--scenario", default="quick/001")
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    frames, boxes = clip(a.scenario)
    runs: dict[str, list[float]] = {n: [] for n in tracker.names()}
    floor = []
    for _ in range(a.repeats):  # interleaved, so machine noise hits every tracker alike
        floor.append(lk_floor(frames, boxes[0]))
        for name in runs:
            runs[name].append(run_tracker(name, frames, boxes))
    med = {n: statistics.median(v) for n, v in runs.items()}
    lk = statistics.median(floor)
    print(f"{a.scenario}: {len(frames)} frames of 640x480, median of {a.repeats} runs")
    for n, v in med.items():
        print(f"{n:9s} {v:6.2f} ms/frame  ({v / lk:4.2f}x the LK floor)")
    print(f"LK floor  {lk:6.2f} ms/frame  (one calcOpticalFlowPyrLK, 50 points, full frame)")
    print(f"HTFOA / FoF = {med['htfoa'] / med['fof']:.2f}")
    if a.json:
        print(json.dumps({"ms_per_frame": {n: round(v, 3) for n, v in med.items()},
                          "lk_floor_ms": round(lk, 3)}))


if __name__ == "__main__":
    main()
