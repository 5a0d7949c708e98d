"""Soak: many env steps with a tracker in the loop, memory watched for growth.

    python benchmarks/soak.py [--json] [--steps 100000] [--tracker htfoa] [--suite quick]

Episodes rotate through the suite's scenarios with a new seed each time, and the tracker is
re-initialised on every episode, as the bench does. Resident memory (VmRSS) is sampled every
``--sample`` steps; the first episodes warm the caches up (``--warmup`` steps), and after that
memory must stay within 10 % of its level at the end of the warm-up (``growth`` <= 0.10).
With ``--json`` the last line is ``{"steps", "steps_per_s", "rss_mib_start", "rss_mib_max",
"rss_mib_end", "rss_mib_warm", "growth"}``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

import tracker
from handsim.env import HandTrackingEnv
from handsim.world.scenario import scenario_names

GROWTH_LIMIT = 0.10


def rss_mib() -> float:
    """This process's resident memory [MiB], from /proc (Linux)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


def soak(steps: int, tracker_name: str, suite: str, warmup: int, sample: int) -> dict:
    names = scenario_names(suite)
    start_rss = rss_mib()
    samples, warm = [], None
    done = episode = 0
    t0 = time.perf_counter()
    with tqdm(total=steps, unit="step", disable=None) as bar:
        while done < steps:
            env = HandTrackingEnv(names[episode % len(names)])
            obs, info = env.reset(seed=1000 + episode)
            t = tracker.make(tracker_name)
            started = False
            for _ in range(env.scenario.frames - 1):
                if not started and info["hand_visible_fraction"] >= 1.0:
                    t.init(obs, tuple(int(v) for v in info["hand_bbox"]))
                    started = True
                    action = info["hand_centroid"]
                elif started:
                    r = t.update(obs)
                    action = np.clip(np.nan_to_num(r.centroid, nan=320.0), 0, [640, 480])
                else:
                    action = np.array([320.0, 240.0])
                obs, _, term, _, info = env.step(np.asarray(action, np.float32))
                done += 1
                bar.update(1)
                if done % sample == 0:
                    samples.append(rss_mib())
                    if warm is None and done >= warmup:
                        warm = samples[-1]
                if term or done >= steps:
                    break
            env.close()
            episode += 1
    elapsed = time.perf_counter() - t0
    end = rss_mib()
    warm = warm if warm is not None else end
    peak_after = max([s for i, s in enumerate(samples) if (i + 1) * sample >= warmup] or [end])
    return {"steps": done, "steps_per_s": round(done / elapsed, 1),
            "rss_mib_start": round(start_rss, 1), "rss_mib_max": round(max(samples + [end]), 1),
            "rss_mib_end": round(end, 1), "rss_mib_warm": round(warm, 1),
            "growth": round(max(peak_after, end) / warm - 1, 4)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--steps", type=int, default=100_000)
    p.add_argument("--tracker", default="htfoa", choices=tracker.names())
    p.add_argument("--suite", default="quick")
    p.add_argument("--warmup", type=int, default=5_000, help="steps before memory is judged")
    p.add_argument("--sample", type=int, default=500, help="steps between memory samples")
    a = p.parse_args()
    r = soak(a.steps, a.tracker, a.suite, a.warmup, a.sample)
    verdict = "within" if r["growth"] <= GROWTH_LIMIT else "OVER"
    print(f"{r['steps']} steps at {r['steps_per_s']} steps/s with {a.tracker}; RSS "
          f"{r['rss_mib_start']} MiB at start, {r['rss_mib_warm']} after warm-up, max "
          f"{r['rss_mib_max']}, end {r['rss_mib_end']}: growth {r['growth']:+.1%} "
          f"({verdict} the {GROWTH_LIMIT:.0%} limit)")
    if a.json:
        print(json.dumps(r))


if __name__ == "__main__":
    main()
