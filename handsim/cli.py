"""``handtrack``: the project's one command.

Subcommands: ``bench`` (every tracker on a suite, scored as the paper's Table 2), ``sweep`` (one
parameter over values, the paper's Figure 3), ``track`` (a camera, video or folder, live),
``score`` (a tracker on an annotated clip), ``render`` (a scenario to video, truth CSV and
contact sheet) and ``list`` (the shipped scenarios). User mistakes print one line and exit with
status 2, without a traceback.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from pathlib import Path

from handsim.errors import HandsimError
from handsim.eval import outputs

MAX_SEED = 2**31 - 1  # numpy's legacy seed range, which a scenario's seed also keeps to

EXIT_USER_ERROR = 2
EXIT_INTERRUPTED = 130  # as a shell reports a command ended by Ctrl-C
EXIT_BROKEN_PIPE = 141  # as a shell reports a command ended by SIGPIPE (``| head``)


def _progress(total: int, desc: str):
    from tqdm import tqdm

    return tqdm(total=total, unit="frame", desc=desc, disable=None, smoothing=0.1)


def _scenario_input(spec: str) -> dict[str, Path | None]:
    return {"SCENARIO": Path(spec) if Path(spec).is_file() else None}


def _render(args: argparse.Namespace) -> int:
    from handsim.env import HandTrackingEnv
    from handsim.eval.clip import render_clip

    outs = {"--out": outputs.output_file("--out", args.out, (".mp4",)),
            "--truth": outputs.output_file("--truth", args.truth, (".csv",)),
            "--preview": args.preview and outputs.output_file("--preview", args.preview,
                                                              (".png",)),
            "--masks": args.masks and outputs.output_file("--masks", args.masks, (".npz",)),
            "--frames": args.frames and outputs.empty_folder("--frames", args.frames)}
    outputs.check_distinct(_scenario_input(args.scenario), outs)
    env = HandTrackingEnv(scenario=args.scenario)
    seed = env.scenario.seed if args.seed is None else args.seed
    with _progress(env.scenario.frames, env.scenario.name) as bar:
        summary = render_clip(env, seed, outs["--out"], outs["--truth"], outs["--preview"],
                              bar.update, outs["--frames"], outs["--masks"])
    wrote = ", ".join(str(p) for p in outs.values() if p is not None)
    print(f"{env.scenario.name} (type {env.scenario.type}, seed {seed}): {summary['frames']} "
          f"frames, hand over the face in {summary['over_face_frames']}; wrote {wrote}")
    return 0


def _suite_frames(suite: str) -> int:
    from handsim.eval.bench import load_suite

    return sum(s.frames for s in load_suite(suite)[1])


def _run_folder(args: argparse.Namespace) -> Path:
    """``--out`` of bench and sweep, checked: a writable folder, not inside the suite folder."""
    if args.resume and args.force:
        raise HandsimError("--resume keeps the saved runs and --force replaces them; give one")
    out = outputs.output_folder("--out", args.out)
    suite = Path(args.suite)
    outputs.check_distinct({"--suite": suite if suite.exists() else None}, {"--out": out})
    return out


def _trackers(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def _bench(args: argparse.Namespace) -> int:
    import time

    from handsim.eval import report
    from handsim.eval.bench import bench
    from handsim.eval.results import PRECISION_PNG, RESULTS, TABLE2_PNG

    out = _run_folder(args)
    start = time.perf_counter()
    with _progress(_suite_frames(args.suite), f"bench {args.suite}") as bar:
        results = bench(args.suite, _trackers(args.trackers), args.jobs, out, args.resume,
                        progress=bar.update, force=args.force)
    elapsed = time.perf_counter() - start
    for name, plot in ((TABLE2_PNG, report.plot_table2), (PRECISION_PNG, report.plot_precision)):
        with outputs.atomic(out / name) as tmp:
            plot(results, tmp)
    print(report.table2(results))
    print(f"\n{len(results['runs'])} runs on {len(results['sequences'])} sequences in "
          f"{elapsed:.1f} s; wrote {out / RESULTS}, {out / TABLE2_PNG}, {out / PRECISION_PNG}")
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

    from handsim.eval import report
    from handsim.eval.bench import bench, check_trackers

    values = [_value(v.strip()) for v in args.values.split(",") if v.strip()]
    if not values:
        raise HandsimError("VALUES must be a comma-separated list, such as 5,10,15,20,25")
    if len(set(map(str, values))) != len(values):
        raise HandsimError(f"VALUES {args.values!r} repeats a value; give each value once")
    for v in values:
        check_trackers([args.tracker], {args.tracker: {args.param: v}})
    out = _run_folder(args)
    by_value = []
    with _progress(_suite_frames(args.suite) * len(values), f"sweep {args.param}") as bar:
        for v in values:
            sub = out / f"sweep_{args.tracker}_{args.param}_{v}"
            by_value.append(bench(args.suite, [args.tracker], args.jobs, sub, args.resume,
                                  {args.tracker: {args.param: v}}, progress=bar.update,
                                  force=args.force))
    table, fig3 = report.figure3(args.tracker, args.param, values, by_value)
    with outputs.atomic(out / "figure3.json") as tmp:
        tmp.write_text(json.dumps({"tracker": args.tracker, "param": args.param,
                                   "suite": args.suite, **fig3}, indent=1))
    with outputs.atomic(out / "figure3.png") as tmp:
        report.plot_figure3(args.param, fig3, tmp)
    print(table)
    print(f"\nwrote {out / 'figure3.png'}, {out / 'figure3.json'}")
    return 0


def _track(args: argparse.Namespace) -> int:
    from tracker.live.loop import parse_init, track
    from tracker.live.sources import SourceError

    source = Path(args.source)
    outs = {"--out": outputs.output_file("--out", args.out),
            "--video": args.video and outputs.output_file("--video", args.video, (".mp4",))}
    outputs.check_distinct({"--source": source if source.exists() else None}, outs)
    try:
        init = parse_init(args.init)
        view = None
        if args.view:
            from tracker.live.view import ViewServer

            try:
                view = ViewServer(args.host, args.port)
            except OSError as exc:
                raise HandsimError(f"cannot serve the view on {args.host}:{args.port}: "
                                   f"{exc.strerror}; try --port") from None
            print(f"live view: {view.url}", flush=True)
        try:
            summary = track(args.source, outs["--out"], args.tracker, init, outs["--video"],
                            view, announce=lambda s: print(s, flush=True))
        finally:
            if view is not None:
                view.close()
    except (SourceError, ValueError) as exc:
        raise HandsimError(str(exc)) from None
    print(summary.line())
    return EXIT_INTERRUPTED if summary.interrupted else 0


def _score(args: argparse.Namespace) -> int:
    import json

    from handsim.eval.clip_score import score_clip

    run = score_clip(args.video, Path(args.truth), args.tracker,
                     Path(args.masks) if args.masks else None)
    if args.json:
        print(json.dumps(run))
    else:
        for key in ("sequence", "tracker", "frames", "start", "tracked_frames",
                    "judged_frames", "on_hand_fraction", "precision_20px", "mean_center_error_px",
                    "ms_per_frame", "lost_at", "lost_cause"):
            print(f"{key:22s} {run[key]}")
    return 0


def _list(args: argparse.Namespace) -> int:
    from handsim.world.scenario import load_scenario, scenario_names

    for name in scenario_names(args.suite):
        s = load_scenario(name)
        print(f"{name:24s} type {s.type}  {s.frames:5d} frames  {s.person.name:5s} "
              f"{s.motion.kind}")
    return 0


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be a whole number from 0 to {MAX_SEED}, "
                                         f"got {text!r}")
    return value


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port number from 1 to 65535, got {text!r}")
    return value


def _run_options(p: argparse.ArgumentParser) -> None:
    """The options bench and sweep share."""
    p.add_argument("--suite", default="quick", help="quick, table1, extra, or a folder of .toml")
    p.add_argument("--jobs", type=_positive, default=None, help="processes (default: all cores)")
    p.add_argument("--out", default="results", help="output folder (default: ./results)")
    p.add_argument("--resume", action="store_true", help="keep the runs already in --out")
    p.add_argument("--force", action="store_true",
                   help="replace the results of another run in --out")


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage mistake said in one line like every other user mistake."""

    def error(self, message: str):
        self.exit(EXIT_USER_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    import tracker

    tracker_names = tracker.names()
    parser = _Parser(
        prog="handtrack", description="Score hand trackers on simulated webcam clips (bench, "
        "sweep), track a camera or a video (track, score), render scenarios (render, list).")
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("bench", help="score trackers on a suite (the paper's Table 2)")
    b.add_argument("--trackers", default=",".join(tracker_names),
                   help="comma-separated tracker names")
    _run_options(b)
    b.set_defaults(func=_bench)
    w = sub.add_parser("sweep", help="one tracker parameter over values (the paper's Figure 3)")
    w.add_argument("tracker", help="a tracker name, such as htfoa")
    w.add_argument("param", help="a parameter of that tracker, such as n_nby")
    w.add_argument("values", help="comma-separated values, such as 5,10,15,20,25")
    _run_options(w)
    w.set_defaults(func=_sweep)
    t = sub.add_parser("track", help="track a camera, a video or a folder of images")
    t.add_argument("--source", required=True, help="0, /dev/video0, clip.mp4 or frames_dir/")
    t.add_argument("--tracker", default="htfoa", choices=tracker_names)
    t.add_argument("--init", default="auto", help="x,y,w,h or auto (hold a hand in the box)")
    t.add_argument("--out", required=True, help="trajectory CSV, written as it goes")
    t.add_argument("--video", default=None, help="also write an annotated video (.mp4)")
    t.add_argument("--view", action="store_true", help="serve a live view over HTTP")
    t.add_argument("--host", default="127.0.0.1", help="view address (default: loopback)")
    t.add_argument("--port", type=_port, default=8765, help="view port (default: 8765)")
    t.set_defaults(func=_track)
    s = sub.add_parser("score", help="score a tracker on an annotated clip")
    s.add_argument("--video", required=True, help="clip.mp4 or frames_dir/")
    s.add_argument("--truth", required=True, help="truth.csv (ours) or groundtruth_rect.txt")
    s.add_argument("--masks", default=None, help="hand masks from handtrack render --masks")
    s.add_argument("--tracker", default="htfoa", choices=tracker_names)
    s.add_argument("--json", action="store_true", help="print the metrics as one JSON line")
    s.set_defaults(func=_score)
    r = sub.add_parser("render", help="render a scenario to a video with ground truth")
    r.add_argument("scenario", help="a shipped name (quick/001, table1/011-3) or a .toml path")
    r.add_argument("--seed", type=_seed, default=None, help="episode seed (default: the file's)")
    r.add_argument("--out", required=True, help="output video (.mp4)")
    r.add_argument("--truth", required=True, help="output ground truth (.csv)")
    r.add_argument("--preview", default=None, help="output contact sheet (.png)")
    r.add_argument("--frames", default=None, help="also write lossless PNG frames to a folder")
    r.add_argument("--masks", default=None, help="also write the hand masks (.npz), for score")
    r.set_defaults(func=_render)
    ls = sub.add_parser("list", help="list the shipped scenarios")
    ls.add_argument("--suite", choices=("quick", "table1", "extra"), default=None)
    ls.set_defaults(func=_list)
    return parser


def _terminate(signum, frame) -> None:
    raise KeyboardInterrupt  # SIGTERM stops a command as Ctrl-C does: what finished is saved


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        return args.func(args)
    except HandsimError as exc:
        print(f"handtrack: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("handtrack: interrupted; what finished is saved (bench and sweep: rerun with "
              "--resume)", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader (``| head``) has gone: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    finally:
        signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
