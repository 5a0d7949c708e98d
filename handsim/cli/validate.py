"""``handtrack validate``: every tracker on real clips and on their twins, and how well the
simulator's verdicts predict the real ones (:mod:`handsim.eval.validate`)."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval.formats import outputs, strict_json

#: The stages each clip goes through, as the stage times name them.
STAGES = {"read": "read", "twin": "make twin", "real_trackers": "trackers on real",
          "twin_render": "render twin", "twin_trackers": "trackers on twin"}


def plate_frames_arg(text: str) -> tuple[str, tuple[int, int]]:
    """``NAME=A:B``: clip NAME's frames A to B (0-based, both included) hold no hand."""
    name, sep, frames = text.rpartition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"must be CLIP=FIRST:LAST (a clip's name as validate "
                                         f"lists it, then its hand-free frames), got {text!r}")
    return name, a.frame_range(frames)


def _plate_frames(given: list | None, names: list[str]) -> dict[str, tuple[int, int]]:
    out: dict[str, tuple[int, int]] = {}
    for name, frames in given or []:
        if name not in names:
            raise HandsimError(f"--plate-frames names clip {name!r}, which is not among the "
                               f"clips found ({', '.join(names)})")
        if name in out:
            raise HandsimError(f"--plate-frames names clip {name!r} twice; give it once")
        out[name] = frames
    return out


def validate(ns: argparse.Namespace) -> int:
    from handsim.cli.live import tracker_output_to_stderr
    from handsim.eval.formats.truth_csv import read_truth
    from handsim.eval.scoring.sequence import check_trackers
    from handsim.eval.validate import clips, gate, report, runner, store

    trackers = a.tracker_list(ns.trackers)
    params = a.tracker_params(ns.params, trackers)
    check_trackers(trackers, params)
    real = Path(ns.real)
    found = clips.find_clips(real)
    plate = _plate_frames(ns.plate_frames, [c.name for c in found])
    out = outputs.output_folder("--out", ns.out)
    baseline_path = Path(ns.baseline) if ns.baseline else None
    outputs.check_distinct({"--real": real, "--baseline": baseline_path}, {"--out": out})
    if baseline_path is not None and baseline_path.resolve() == (out / store.VALIDATE_JSON
                                                                 ).resolve():
        raise HandsimError(f"--baseline {baseline_path} is the validate.json this run writes; "
                           "copy it out of --out first")
    baseline = store.read_baseline(baseline_path) if baseline_path else None
    seeds = runner.TWIN_SEEDS if ns.twin_seeds is None else ns.twin_seeds
    plan = runner.Plan(real, out, tuple(trackers), params, plate, seeds)
    total = sum((1 + seeds) * len(read_truth(c.truth)) for c in found)
    start = time.perf_counter()
    with a.progress(total, f"validate {real.name or real}") as bar, \
            tracker_output_to_stderr():
        doc = runner.validate(plan, found, ns.resume, ns.force, progress=bar.update,
                              status=lambda text: bar.set_postfix_str(text, refresh=False))
    elapsed = time.perf_counter() - start
    pictures = _draw(doc, out)
    page = out / store.REPORT_HTML
    with outputs.atomic(page) as tmp:
        tmp.write_text(report.page(doc, out, pictures), encoding="utf-8")
    print(report.table(doc) + "\n\n" + report.totals(doc))
    stages = ", ".join(f"{label} {doc['seconds'].get(k, 0.0):.1f} s"
                       for k, label in STAGES.items())
    print(f"\n{len(doc['clips'])} clips x {len(trackers)} trackers in {elapsed:.1f} s ({stages}"
          f"; resumed clips count their saved times); wrote {out / store.VALIDATE_JSON}, "
          f"{page}, {out / store.OVERVIEW_PNG}, {out / store.PLOTS}/")
    code = 0
    if baseline is not None:
        comparison = gate.compare(doc["pairs"], baseline["pairs"])
        print("\n" + gate.report(comparison, baseline_path))
        code = a.EXIT_REGRESSION if comparison.regressions else 0
    if ns.json:
        print(strict_json.dumps({k: doc[k] for k in ("reproduced", "spurious", "tau",
                                                     "replay_error_hw", "pairs")}))
    return code


def _draw(doc: dict, out: Path) -> dict[str, str]:
    """The overview and per-tracker PNGs, written atomically; their paths in ``out`` by name."""
    from handsim.eval.validate import plots, store
    from handsim.eval.validate.clips import file_stem

    judged = {c["clip"]: c["judged_frames"] for c in doc["clips"]}
    written = {"overview": store.OVERVIEW_PNG}
    with outputs.atomic(out / store.OVERVIEW_PNG) as tmp:
        plots.plot_overview(doc, tmp)
    (out / store.PLOTS).mkdir(exist_ok=True)
    for t in doc["trackers"]:
        rel = f"{store.PLOTS}/{file_stem(t)}.png"
        with outputs.atomic(out / rel) as tmp:
            plots.plot_tracker(t, doc["pairs"], judged, tmp)
        written[t] = rel
    return written


def add_parsers(sub) -> None:
    import tracker

    v = sub.add_parser("validate", help="trackers on real clips and on their twins: does the "
                       "simulator predict real footage?")
    v.add_argument("--real", required=True,
                   help="folder of real clips: every video with NAME.truth.csv beside it and "
                   "every frame folder with truth.csv inside, subfolders included")
    v.add_argument("--trackers", default=",".join(tracker.BENCH),
                   help=f"comma-separated tracker names or import paths; default: "
                   f"{','.join(tracker.BENCH)}")
    v.add_argument("--params", default=None,
                   help='tracker parameters as JSON: \'{"htfoa": {"n_nby": 15}}\'')
    v.add_argument("--out", default="validate",
                   help="output folder (default: ./validate): validate.json, report.html, "
                   "validate.png, plots/, twins/, clips/, strips/")
    v.add_argument("--resume", action="store_true", help="keep the clips already done in --out")
    v.add_argument("--force", action="store_true",
                   help="replace the results of another run in --out")
    v.add_argument("--baseline", default=None,
                   help="a saved validate.json; exit 1 when reproduced or tau drops")
    v.add_argument("--plate-frames", type=plate_frames_arg, action="append", default=None,
                   metavar="CLIP=A:B",
                   help="draw clip CLIP's twin over its own frames A to B (0-based, both "
                   "included), which must hold no hand; repeat per clip")
    v.add_argument("--twin-seeds", type=a.positive, default=None,
                   help="seeds each twin renders with; its verdict is the median run's "
                        "(default 3)")
    v.add_argument("--json", action="store_true",
                   help="end with one JSON line: reproduced, spurious, tau, replay_error_hw, "
                   "pairs")
    v.set_defaults(func=validate)
