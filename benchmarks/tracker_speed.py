"""Tracker speed: median ms per 640x480 frame of each tracker, beside the LK floor.

    python benchmarks/tracker_speed.py [--json] [--scenario quick/001] [--repeats 5]

Every tracker runs over the same handsim clip (rendered once, >= 300 frames), from the true
hand box of the first frame, ``--repeats`` times, all trackers and the floor taking turns
frame by frame; the figure is the median of the per-run means. A tracker that reports itself
lost is started again from the true box of that frame (start included in the time), so that
every frame is a frame of real tracking work. The floor, measured in the same runs: one
``cv2.calcOpticalFlowPyrLK`` call per frame for 50 points with HandVu's settings on the full
grey frames (conversion not counted). With ``--json``
the last line is ``{"ms_per_frame": {...}, "lk_floor_ms": ..., "x_htfoa": {...}}`` (each
tracker's time over HTFOA's, median of the per-run ratios, when HTFOA runs), plus
``"summed_ms"`` (the trackers' ms per frame added up) and ``"first_update_s_cold"`` /
``"first_update_s_warm"``: a fresh process's ``import tracker``, then every tracker's ``init``
and first ``update`` on a small frame, with an empty and with a filled compile cache (the
compiled kernels' cost at start, :mod:`fresh_process`).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import cv2
import numpy as np
from fresh_process import first_call_seconds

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


def run_lockstep(names: list[str], frames: list[np.ndarray], boxes) -> dict[str, float]:
    """Mean ms per frame of each tracker, all stepping through the clip together.

    Frame by frame, every tracker (and the LK floor) takes its turn, so that the machine's
    bursts of load fall on all of them alike and their ratios hold.
    """
    trackers = {n: tracker.make(n) for n in names}
    for t in trackers.values():
        t.init(frames[0], boxes[0])
    spent = dict.fromkeys([*names, "lk_floor"], 0.0)
    lk = LKSettings()
    x, y, w, h = boxes[0]
    pts = np.random.default_rng(0).uniform((x, y), (x + w, y + h), (50, 2))
    pts = pts.astype(np.float32).reshape(-1, 1, 2)
    prev = cv2.cvtColor(frames[0], cv2.COLOR_RGB2GRAY)
    for f, box in zip(frames[1:], boxes[1:], strict=True):
        gray = cv2.cvtColor(f, cv2.COLOR_RGB2GRAY)
        start = time.perf_counter()
        cv2.calcOpticalFlowPyrLK(prev, gray, pts, None, winSize=(lk.win, lk.win),
                                 maxLevel=lk.levels, criteria=lk.criteria)
        spent["lk_floor"] += time.perf_counter() - start
        prev = gray
        for n, t in trackers.items():
            start = time.perf_counter()
            if t.update(f).lost and box is not None:
                t.init(f, box)
            spent[n] += time.perf_counter() - start
    return {n: v / (len(frames) - 1) * 1e3 for n, v in spent.items()}


def per_run_ratio(runs: list[dict[str, float]], a: str, b: str) -> float | None:
    """Median over the runs of ``a``'s time over ``b``'s (None unless both ran): a ratio
    measured within each run holds on a machine whose speed drifts between runs."""
    if a not in runs[0] or b not in runs[0]:
        return None
    return statistics.median(r[a] / r[b] for r in runs)


def first_updates(names: list[str]) -> tuple[float, float]:
    """(cold, warm) seconds of a fresh process's first init and update of each tracker."""
    return first_call_seconds(f"""
import numpy as np
import tracker
frame = np.zeros((120, 160, 3), np.uint8)
frame[40:80, 60:100] = (200, 140, 110)
for name in {names!r}:
    t = tracker.make(name)
    t.init(frame, (60, 40, 40, 40))
    t.update(frame)
""")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--scenario", default="quick/001")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--trackers", default=",".join(tracker.BENCH),
                   help="comma-separated names (default: the bench's; add opencv-mil, "
                   "plugins or import paths to compare)")
    a = p.parse_args()
    names = [n.strip() for n in a.trackers.split(",") if n.strip()]
    if a.repeats < 1 or not names:
        p.error("--repeats must be at least 1 and --trackers name at least one tracker")
    try:
        for n in names:
            tracker.make(n)
        frames, boxes = clip(a.scenario)
    except ValueError as exc:  # a bad tracker name or scenario (HandsimError)
        p.error(str(exc))
    runs = [run_lockstep(names, frames, boxes) for _ in range(a.repeats)]
    med = {n: statistics.median(r[n] for r in runs) for n in names}
    lk = statistics.median(r["lk_floor"] for r in runs)
    to_htfoa = {n: per_run_ratio(runs, n, "htfoa") for n in names}
    print(f"{a.scenario}: {len(frames)} frames of 640x480, median of {a.repeats} runs")
    for n, v in med.items():
        vs = "" if to_htfoa[n] is None else f", {to_htfoa[n]:4.2f}x HTFOA"
        print(f"{n:9s} {v:6.2f} ms/frame  ({v / lk:4.2f}x the LK floor{vs})")
    print(f"LK floor  {lk:6.2f} ms/frame  (one calcOpticalFlowPyrLK, 50 points, full frame)")
    fof = per_run_ratio(runs, "htfoa", "fof")
    if fof is not None:
        print(f"HTFOA / FoF = {fof:.2f} (median of the per-run ratios)")
    summed = sum(med.values())
    cold, warm = first_updates(names)
    print(f"summed    {summed:6.2f} ms/frame  (the {len(names)} trackers' medians added up)")
    print(f"first init and update in a fresh process: {cold:.2f} s with an empty compile "
          f"cache, {warm:.2f} s with a filled one")
    if a.json:
        print(json.dumps({"ms_per_frame": {n: round(v, 3) for n, v in med.items()},
                          "lk_floor_ms": round(lk, 3),
                          "x_htfoa": {n: round(r, 3) for n, r in to_htfoa.items()
                                      if r is not None},
                          "summed_ms": round(summed, 3), "first_update_s_cold": round(cold, 2),
                          "first_update_s_warm": round(warm, 2)}))


if __name__ == "__main__":
    main()
