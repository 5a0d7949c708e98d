"""Export speed: ``handtrack export`` of a suite by the wall clock, in s and frames a second.

    python benchmarks/export_speed.py [--json] [--suite quick] [--format got10k] [--image jpg]
                                      [--jobs N] [--seeds 1] [--repeats 3]

Each run is the whole command (``python -m handsim.cli export``, its start and imports
included) into a new temporary folder, removed afterwards; the figures are the medians of
``--repeats`` runs (the machine is shared and noisy). The goal: the quick suite (8 scenarios x
300 frames) under 60 s on 2 cores. With ``--json`` the last line is
``{"suite", "format", "image", "jobs", "frames", "seconds", "frames_per_s", "runs_s", "mib"}``.
"""

from __future__ import annotations

import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from handsim.cli import args
from handsim.eval.datasets.layouts import IMAGES, LAYOUTS

GOAL_S = 60.0  # [s] the quick suite's export on 2 cores (issue #31)
WROTE = re.compile(r"wrote (\d+) sequences?, (\d+) frames")


def one_run(suite: str, fmt: str, image: str, jobs: int, seeds: int) -> tuple[float, int, float]:
    """(seconds, frames written, MiB on disk) of one export into a fresh temporary folder."""
    with tempfile.TemporaryDirectory(prefix="export_speed_") as tmp:
        out = Path(tmp) / "out"
        cmd = [sys.executable, "-m", "handsim.cli", "export", "--suite", suite, "--format", fmt,
               "--image", image, "--jobs", str(jobs), "--seeds", str(seeds), "--out", str(out)]
        start = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, text=True)
        seconds = time.perf_counter() - start
        if done.returncode != 0:
            sys.exit(f"export_speed.py: error: {done.stderr.strip().splitlines()[-1]}")
        frames = int(WROTE.search(done.stdout).group(2))
        size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    return seconds, frames, size / 2**20


def main() -> None:
    p = args.Parser(prog="export_speed.py", description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--suite", default="quick")
    p.add_argument("--format", choices=tuple(LAYOUTS), default="got10k")
    p.add_argument("--image", choices=IMAGES, default="jpg")
    p.add_argument("--jobs", type=args.positive, default=os.cpu_count() or 1)
    p.add_argument("--seeds", type=args.positive, default=1)
    p.add_argument("--repeats", type=args.positive, default=3)
    a = p.parse_args()
    runs = [one_run(a.suite, a.format, a.image, a.jobs, a.seeds) for _ in range(a.repeats)]
    seconds = statistics.median(r[0] for r in runs)
    frames, mib = runs[0][1], runs[0][2]
    rate = frames / seconds
    print(f"export {a.suite} as {a.format} ({a.image}), {a.jobs} jobs, "
          + (f"{a.repeats} runs, median" if a.repeats > 1 else "1 run"))
    print(f"{seconds:.1f} s for {frames} frames: {rate:.0f} frames/s, {mib:.0f} MiB  runs: "
          + ", ".join(f"{r[0]:.1f}" for r in runs) + f" s (goal for quick on 2 cores: < "
          f"{GOAL_S:.0f} s)")
    if a.json:
        print(json.dumps({"suite": a.suite, "format": a.format, "image": a.image,
                          "jobs": a.jobs, "frames": frames, "seconds": round(seconds, 2),
                          "frames_per_s": round(rate, 1),
                          "runs_s": [round(r[0], 2) for r in runs], "mib": round(mib, 1)}))


if __name__ == "__main__":
    main()
