"""``handtrack export``: a suite written as an OTB, GOT-10k or VOT dataset, for a tracking
researcher's own toolkit."""

from __future__ import annotations

import argparse
from pathlib import Path

from handsim.cli import args as a
from handsim.eval.formats import outputs


def export(ns: argparse.Namespace) -> int:
    from handsim.eval.datasets import export as ex

    out = outputs.output_folder("--out", ns.out)
    suite = Path(ns.suite)
    outputs.check_distinct({"--suite": suite if suite.exists() else None,
                            "--plate": ns.plate and Path(ns.plate)}, {"--out": out})
    scenarios, label = a.suite_over_plate(ns)
    p = ex.plan(scenarios, ns.format, out, ns.seeds, ns.image, ns.resume, name=label)
    with a.progress(p.frames, f"export {label} as {p.layout.title}") as bar:
        done = ex.run(p, ns.jobs, bar.update,
                      status=lambda text: bar.set_postfix_str(text, refresh=False))
    count = f"{done['sequences']} sequence{'s' if done['sequences'] != 1 else ''}"
    print(f"wrote {count}, {done['frames']} frames, as {p.layout.title} "
          f"in {done['root']}; load with {ex.how_to_load(ns.format, done['root'])}")
    return 0


def add_parsers(sub) -> None:
    from handsim.eval.datasets.layouts import IMAGES, LAYOUTS

    e = sub.add_parser("export", help="write a suite as an OTB, GOT-10k or VOT dataset")
    e.add_argument("--suite", default="quick", help="quick, table1, extra, two_hands, one "
                   "scenario (quick/001), or a folder of .toml")
    e.add_argument("--seeds", type=a.positive, default=1,
                   help="sequences per scenario: its seed, seed + 1, ... (default 1)")
    e.add_argument("--format", required=True, choices=tuple(LAYOUTS),
                   help="the dataset layout: otb, got10k (its val subset) or vot")
    e.add_argument("--out", required=True, help="a new or empty folder (or this export's)")
    e.add_argument("--image", choices=IMAGES, default="jpg",
                   help="frames as JPEG (default, quality 95) or lossless PNG (not got10k)")
    e.add_argument("--jobs", type=a.positive, default=None, help="processes (default: all cores)")
    e.add_argument("--resume", action="store_true",
                   help="keep the sequences an interrupted export of this run finished")
    a.plate_options(e)
    e.set_defaults(func=export)
