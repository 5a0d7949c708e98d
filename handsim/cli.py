"""``handtrack``: the project's one command.

Subcommands: ``bench`` (every tracker on a suite, scored as the paper's Table 2), ``sweep`` (one
parameter over values, the paper's Figure 3), ``render`` (a scenario to video, truth CSV and
contact sheet) and ``list`` (the shipped scenarios). User mistakes print one line and exit with
status 2, without a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from handsim.errors import HandsimError

EXIT_USER_ERROR = 2


def _render(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from handsim.env import HandTrackingEnv
    from handsim.video import render_clip

    env = HandTrackingEnv(scenario=args.scenario)
    seed = env.scenario.seed if args.seed is None else args.seed
    with tqdm(total=env.scenario.frames, unit="frame", desc=env.scenario.name,
              disable=None) as bar:
        summary = render_clip(env, seed, Path(args.out), Path(args.truth),
                              Path(args.preview) if args.preview else None, bar.update)
    print(f"{env.scenario.name} (type {env.scenario.type}, seed {seed}): {summary['frames']} "
          f"frames, hand over the face in {summary['over_face_frames']}; wrote {args.out}, "
          f"{args.truth}" + (f", {args.preview}" if args.preview else ""))
    return 0


def _progress(total: int, desc: str):
    from tqdm import tqdm

    return tqdm(total=total, unit="frame", desc=desc, disable=None, smoothing=0.1)


def _suite_frames(suite: str) -> int:
    from handsim.bench import suite_scenarios
    from handsim.scenario import load_scenario

    return sum(load_scenario(n).frames for n in suite_scenarios(suite))


def _bench(args: argparse.Namespace) -> int:
    import time

    from handsim import report
    from handsim.bench import bench

    out = Path(args.out)
    trackers = [t.strip() for t in args.trackers.split(",") if t.strip()]
    start = time.perf_counter()
    with _progress(_suite_frames(args.suite), f"bench {args.suite}") as bar:
        results = bench(args.suite, trackers, args.jobs, out, args.resume, progress=bar.update)
    elapsed = time.perf_counter() - start
    report.plot_table2(results, out / "table2.png")
    report.plot_precision(results, out / "precision.png")
    print(report.table2(results))
    print(f"\n{len(results['runs'])} runs on {len(results['sequences'])} sequences in "
          f"{elapsed:.1f} s; wrote {out / 'results.json'}, {out / 'table2.png'}, "
          f"{out / 'precision.png'}")
    return 0


def _value(text: str):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def _sweep(args: argparse.Namespace) -> int:
    import json

    from handsim import report
    from handsim.bench import bench, check_trackers

    values = [_value(v.strip()) for v in args.values.split(",") if v.strip()]
    if not values:
        raise HandsimError("VALUES must be a comma-separated list, such as 5,10,15,20,25")
    for v in values:
        check_trackers([args.tracker], {args.tracker: {args.param: v}})
    out = Path(args.out)
    by_value = []
    with _progress(_suite_frames(args.suite) * len(values), f"sweep {args.param}") as bar:
        for v in values:
            sub = out / f"sweep_{args.tracker}_{args.param}_{v}"
            by_value.append(bench(args.suite, [args.tracker], args.jobs, sub, args.resume,
                                  {args.tracker: {args.param: v}}, progress=bar.update))
    table, fig3 = report.figure3(args.tracker, args.param, values, by_value)
    (out / "figure3.json").write_text(json.dumps({"tracker": args.tracker, "param": args.param,
                                                  "suite": args.suite, **fig3}, indent=1))
    report.plot_figure3(args.param, fig3, out / "figure3.png")
    print(table)
    print(f"\nwrote {out / 'figure3.png'}, {out / 'figure3.json'}")
    return 0


def _list(args: argparse.Namespace) -> int:
    from handsim.scenario import load_scenario, scenario_names

    for name in scenario_names(args.suite):
        s = load_scenario(name)
        print(f"{name:24s} type {s.type}  {s.frames:5d} frames  {s.person.name:5s} "
              f"{s.motion.kind}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="handtrack", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bench", help="score trackers on a suite (the paper's Table 2)")
    b.add_argument("--suite", default="quick", help="quick, table1, extra, or a folder of .toml")
    b.add_argument("--trackers", default="htfoa,fof,msepf,camshift",
                   help="comma-separated tracker names")
    b.add_argument("--jobs", type=int, default=None, help="processes (default: all cores)")
    b.add_argument("--out", default="results", help="output folder (default: ./results)")
    b.add_argument("--resume", action="store_true", help="keep the runs already in --out")
    b.set_defaults(func=_bench)
    w = sub.add_parser("sweep", help="one tracker parameter over values (the paper's Figure 3)")
    w.add_argument("tracker", help="a tracker name, such as htfoa")
    w.add_argument("param", help="a parameter of that tracker, such as n_nby")
    w.add_argument("values", help="comma-separated values, such as 5,10,15,20,25")
    w.add_argument("--suite", default="quick", help="quick, table1, extra, or a folder of .toml")
    w.add_argument("--jobs", type=int, default=None, help="processes (default: all cores)")
    w.add_argument("--out", default="results", help="output folder (default: ./results)")
    w.add_argument("--resume", action="store_true", help="keep the runs already in --out")
    w.set_defaults(func=_sweep)
    r = sub.add_parser("render", help="render a scenario to a video with ground truth")
    r.add_argument("scenario", help="a shipped name (quick/001, table1/011-3) or a .toml path")
    r.add_argument("--seed", type=int, default=None, help="episode seed (default: the file's)")
    r.add_argument("--out", required=True, help="output video (.mp4)")
    r.add_argument("--truth", required=True, help="output ground truth (.csv)")
    r.add_argument("--preview", default=None, help="output contact sheet (.png)")
    r.set_defaults(func=_render)
    ls = sub.add_parser("list", help="list the shipped scenarios")
    ls.add_argument("--suite", choices=("quick", "table1", "extra"), default=None)
    ls.set_defaults(func=_list)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except HandsimError as exc:
        print(f"handtrack: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("handtrack: interrupted; what finished is saved (bench and sweep: rerun with "
              "--resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
