"""``handtrack render`` and ``handtrack list``: scenarios to clips with their ground truth."""

from __future__ import annotations

import argparse
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval.formats import outputs
from handsim.world.scenario import SUITES


def render(ns: argparse.Namespace) -> int:
    from handsim.env import HandTrackingEnv
    from handsim.eval.formats.clip_writer import render_clip

    outs = {"--out": outputs.output_file("--out", ns.out, (".mp4",)),
            "--truth": outputs.output_file("--truth", ns.truth, (".csv",)),
            "--preview": ns.preview and outputs.output_file("--preview", ns.preview, (".png",)),
            "--masks": ns.masks and outputs.output_file("--masks", ns.masks, (".npz",)),
            "--keypoints": ns.keypoints and outputs.output_file("--keypoints", ns.keypoints,
                                                                (".csv",)),
            "--frames": ns.frames and outputs.empty_folder("--frames", ns.frames)}
    from handsim.eval.formats.hands_csv import hands_path
    from handsim.world.scenario import load_scenario

    scenario = Path(ns.scenario)
    sc = a.over_plate(load_scenario(ns.scenario), ns)
    if sc.scene.other_hand != "off":  # both hands' landmarks, beside the truth
        outs["the hands file"] = outputs.output_file("the hands file", hands_path(outs["--truth"]),
                                                     (".csv",))
    outputs.check_distinct({"SCENARIO": scenario if scenario.is_file() else None,
                            "the plate": sc.scene.plate and Path(sc.scene.plate)}, outs)
    env = HandTrackingEnv(scenario=sc)
    seed = env.scenario.seed if ns.seed is None else ns.seed
    with a.progress(env.scenario.frames, env.scenario.name) as bar:
        summary = render_clip(env, seed, outs["--out"], outs["--truth"], outs["--preview"],
                              bar.update, outs["--frames"], outs["--masks"], outs["--keypoints"],
                              outs.get("the hands file"))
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


def fidelity(ns: argparse.Namespace) -> int:
    from handsim.eval.bench.runner import load_suite
    from handsim.eval.fidelity import meter as fd
    from handsim.eval.fidelity import sources as fc
    from handsim.eval.fidelity import summary as fr
    from handsim.eval.fidelity import two_hands as th
    from handsim.eval.formats import strict_json
    from tracker.live.sources import SourceError

    real_dir = Path(ns.real)
    if not real_dir.is_dir():
        raise HandsimError(f"--real {real_dir} is not a folder; give a folder of real clips with "
                           "their truth beside them")
    clips = fc.real_clips(real_dir)
    if not clips:
        raise HandsimError(f"--real {real_dir} holds no clip with its truth (NAME.truth.csv "
                           "beside a video, or truth.csv / groundtruth_rect.txt in a frame folder)")
    out = ns.out and outputs.output_folder("--out", ns.out)
    if out:
        outputs.check_distinct({"--real": real_dir, "--plate": ns.plate and Path(ns.plate)},
                               {"--out": out})
    scenarios = [a.over_plate(s, ns) for s in load_suite(ns.suite)[1]]
    sim: dict[str, list[float]] = {}
    sim_hands = []
    with a.progress(sum(s.frames for s in scenarios), f"fidelity {ns.suite}") as bar:
        for sc in scenarios:
            hands = th.InfoHands(sc.camera.fps)
            for name, values in fd.measure(_counted(fc.sim_stream(sc, hands.add), bar)).items():
                sim.setdefault(name, []).extend(values)
            sim_hands.append(hands.samples())
    hand_files = th.real_files(real_dir)
    two = th.compare(fd.pool(sim_hands), th.measure_files(hand_files)) if hand_files else {}
    real = []
    try:
        for source, truth in clips:
            real.append(fd.measure(fc.real_stream(source, truth)))
    except SourceError as exc:
        raise HandsimError(str(exc)) from None
    stats, unmatched = fd.compare(sim, real), fd.one_sided(sim, real)
    if ns.json:
        print(strict_json.dumps({"stats": {k: {f: v[f] for f in ("sim", "real", "ratio", "inside")}
                                    for k, v in stats.items()},
                                 **({"two_hands": two} if hand_files else {})}))
    else:
        print(f"suite {ns.suite} against {len(real)} real clips in {real_dir}:\n")
        print(fr.table(stats, unmatched))
        if hand_files:
            print(f"\ntwo hands: suite {ns.suite} against {len(hand_files)} real two-hand "
                  "clips (*.hands.csv):\n")
            print(fr.two_hand_table(two, [f.name.removesuffix(".hands.csv") for f in hand_files]))
    if out:
        out.mkdir(parents=True, exist_ok=True)
        with outputs.atomic(out / "fidelity.json") as tmp:
            tmp.write_text(strict_json.dumps({"suite": ns.suite, "real": [c for c, _ in clips],
                                       "stats": stats, "one_sided": unmatched,
                                       "two_hands_real": [str(f) for f in hand_files],
                                       "two_hands": two}, indent=1))
        with outputs.atomic(out / "fidelity.png") as tmp:
            fr.plot(sim, real, stats, tmp)
        if not ns.json:
            print(f"\nwrote {out / 'fidelity.json'}, {out / 'fidelity.png'}")
    return 0


def anatomy(ns: argparse.Namespace) -> int:
    from handsim.eval.fidelity import proportions as an
    from handsim.eval.formats import strict_json
    from handsim.world.anatomy import rig_ratios

    files = [Path(f) for f in ns.landmarks]
    for f in files:
        if not f.is_file():
            raise HandsimError(f"{f} is not a file; give landmark CSVs (detected,x0,y0,...)")
    out = ns.out and outputs.output_file("--out", ns.out, (".toml",))
    if out:
        inputs = {f"LANDMARKS #{k}": f for k, f in enumerate(files, 1)}
        outputs.check_distinct(inputs, {"--out": out})
    measured = an.pooled([an.measure_file(f) for f in files])
    if not measured:
        raise HandsimError("no open hand (all four fingers straight) in the landmark files")
    rows = an.compare(measured, rig_ratios())
    print(strict_json.dumps({"ratios": rows}) if ns.json else an.table(rows))
    if out:
        with outputs.atomic(out) as tmp:
            tmp.write_text(an.to_toml(measured, ["/".join(f.parts[-2:]) for f in files]))
    return 0


def postures(ns: argparse.Namespace) -> int:
    import cv2

    from handsim.eval.fidelity.posture_sheet import posture_tiles, sheet
    from handsim.world.scenario import load_scenario

    out = outputs.output_file("--out", ns.out, (".png",))
    scenario = Path(ns.scenario)
    outputs.check_distinct({"SCENARIO": scenario if scenario.is_file() else None}, {"--out": out})
    sc = load_scenario(ns.scenario)
    image = sheet(posture_tiles(sc, sc.seed if ns.seed is None else ns.seed))
    with outputs.atomic(out) as tmp:
        if not cv2.imwrite(str(tmp), cv2.cvtColor(image, cv2.COLOR_RGB2BGR)):
            raise HandsimError(f"cannot write {out}")
    print(f"wrote {out}")
    return 0


def _counted(stream, bar):
    for item in stream:
        bar.update(1)
        yield item


def add_parsers(sub) -> None:
    r = sub.add_parser("render", help="render a scenario to a video with ground truth")
    r.add_argument("scenario", help="a shipped name (quick/001, table1/011-3) or a .toml path")
    r.add_argument("--seed", type=a.seed, default=None, help="episode seed (default: the file's)")
    a.plate_options(r)
    r.add_argument("--out", type=a.opencv_output, required=True, help="output video (.mp4)")
    r.add_argument("--truth", required=True, help="output ground truth (.csv)")
    r.add_argument("--preview", type=a.opencv_output, default=None,
                   help="output contact sheet (.png)")
    r.add_argument("--frames", type=a.opencv_output, default=None,
                   help="also write lossless PNG frames to a new or empty folder")
    r.add_argument("--masks", default=None, help="also write the hand masks (.npz), for score")
    r.add_argument("--keypoints", default=None, help="also write the 21 hand keypoints per "
                   "frame (.csv: frame,x0,y0,v0,...,x20,y20,v20)")
    r.set_defaults(func=render)
    f = sub.add_parser("fidelity", help="the sim-to-real gap: the same statistics on a "
                       "simulated suite and on real clips")
    f.add_argument("--suite", default="quick",
                   help="quick, table1, extra, two_hands, or a folder of .toml")
    f.add_argument("--real", type=a.opencv_video, required=True,
                   help="a folder of real clips, each with its truth (NAME.hands.csv files "
                   "there, both hands' landmarks, add the two-hand statistics)")
    a.plate_options(f)
    f.add_argument("--json", action="store_true", help="print one JSON object")
    f.add_argument("--out", default=None, help="also write fidelity.json and fidelity.png here")
    f.set_defaults(func=fidelity)
    an = sub.add_parser("anatomy", help="hand proportions measured from landmark files, and "
                        "the rig's beside them")
    an.add_argument("landmarks", nargs="+", type=a.opencv_output,
                    help="landmark CSVs (MediaPipe's 21 points; images named in a file column "
                    "are read beside the CSV for finger widths)")
    an.add_argument("--json", action="store_true", help="print one JSON object")
    an.add_argument("--out", default=None, help="also write the measured ratios (.toml), as "
                    "handsim/world/anatomy.toml ships them")
    an.set_defaults(func=anatomy)
    ps = sub.add_parser("postures", help="every posture of the hand side by side (.png)")
    ps.add_argument("scenario", nargs="?", default="quick/000", help="whose hand, light and "
                    "room (a shipped name or a .toml path; default quick/000)")
    ps.add_argument("--seed", type=a.seed, default=None, help="episode seed (default: the file's)")
    ps.add_argument("--out", type=a.opencv_output, required=True, help="output image (.png)")
    ps.set_defaults(func=postures)
    ls = sub.add_parser("list", help="list the shipped scenarios")
    ls.add_argument("--suite", choices=SUITES, default=None)
    ls.set_defaults(func=list_scenarios)
