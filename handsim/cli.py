"""``handtrack``: the project's one command.

Subcommands: ``render`` (a scenario to video, truth CSV and contact sheet) and ``list`` (the
shipped scenarios). User mistakes print one line and exit with status 2, without a traceback.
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
        print("handtrack: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
