"""``handtrack render`` and ``handtrack list``: scenarios to clips with their ground truth."""

from __future__ import annotations

import argparse
from pathlib import Path

from handsim.cli import args as a
from handsim.eval import outputs


def render(ns: argparse.Namespace) -> int:
    from handsim.env import HandTrackingEnv
    from handsim.eval.clip import render_clip

    outs = {"--out": outputs.output_file("--out", ns.out, (".mp4",)),
            "--truth": outputs.output_file("--truth", ns.truth, (".csv",)),
            "--preview": ns.preview and outputs.output_file("--preview", ns.preview, (".png",)),
            "--masks": ns.masks and outputs.output_file("--masks", ns.masks, (".npz",)),
            "--keypoints": ns.keypoints and outputs.output_file("--keypoints", ns.keypoints,
                                                                (".csv",)),
            "--frames": ns.frames and outputs.empty_folder("--frames", ns.frames)}
    scenario = Path(ns.scenario)
    outputs.check_distinct({"SCENARIO": scenario if scenario.is_file() else None}, outs)
    env = HandTrackingEnv(scenario=ns.scenario)
    seed = env.scenario.seed if ns.seed is None else ns.seed
    with a.progress(env.scenario.frames, env.scenario.name) as bar:
        summary = render_clip(env, seed, outs["--out"], outs["--truth"], outs["--preview"],
                              bar.update, outs["--frames"], outs["--masks"], outs["--keypoints"])
    wrote = ", ".join(str(p) for p in outs.values() if p is not None)
    print(f"{env.scenario.name} (type {env.scenario.type}, seed {seed}): {summary['frames']} "
          f"frames, hand over the face in {summary['over_face_frames']}; wrote {wrote}")
    return 0


def list_scenarios(ns: argparse.Namespace) -> int:
    from handsim.world.scenario import load_scenario, scenario_names

    for name in scenario_names(ns.suite):
        s = load_scenario(name)
        print(f"{name:24s} type {s.type}  {s.frames:5d} frames  {s.person.name:5s} "
              f"{s.motion.kind}")
    return 0


def add_parsers(sub) -> None:
    r = sub.add_parser("render", help="render a scenario to a video with ground truth")
    r.add_argument("scenario", help="a shipped name (quick/001, table1/011-3) or a .toml path")
    r.add_argument("--seed", type=a.seed, default=None, help="episode seed (default: the file's)")
    r.add_argument("--out", required=True, help="output video (.mp4)")
    r.add_argument("--truth", required=True, help="output ground truth (.csv)")
    r.add_argument("--preview", default=None, help="output contact sheet (.png)")
    r.add_argument("--frames", default=None, help="also write lossless PNG frames to a new or "
                   "empty folder")
    r.add_argument("--masks", default=None, help="also write the hand masks (.npz), for score")
    r.add_argument("--keypoints", default=None, help="also write the 21 hand keypoints per "
                   "frame (.csv: frame,x0,y0,v0,...,x20,y20,v20)")
    r.set_defaults(func=render)
    ls = sub.add_parser("list", help="list the shipped scenarios")
    ls.add_argument("--suite", choices=("quick", "table1", "extra"), default=None)
    ls.set_defaults(func=list_scenarios)
