"""``handtrack track`` and ``handtrack score``: a tracker on a camera, a video or a folder."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval import outputs

SCORE_KEYS = ("sequence", "tracker", "criterion", "frames", "start", "tracked_frames",
              "judged_frames", "on_hand_fraction", "precision_20px", "mean_center_error_px",
              "ms_per_frame", "lost_at", "lost_cause")


def track(ns: argparse.Namespace) -> int:
    from tracker.live.loop import parse_init, track
    from tracker.live.sources import SourceError

    source = Path(ns.source)
    outs = {"--out": outputs.output_file("--out", ns.out),
            "--video": ns.video and outputs.output_file("--video", ns.video, (".mp4",))}
    outputs.check_distinct({"--source": source if source.exists() else None}, outs)
    params = a.tracker_params(ns.params, [ns.tracker], single=True).get(ns.tracker, {})
    try:
        init = parse_init(ns.init)
        view = None
        if ns.view:
            from tracker.live.view import ViewServer

            try:
                view = ViewServer(ns.host, ns.port)
            except OSError as exc:
                raise HandsimError(f"cannot serve the view on {ns.host}:{ns.port}: "
                                   f"{exc.strerror}; try --port") from None
            print(f"live view: {view.url}", flush=True)
        try:
            summary = track(ns.source, outs["--out"], ns.tracker, init, outs["--video"],
                            view, params=params, announce=lambda s: print(s, flush=True))
        finally:
            if view is not None:
                view.close()
    except (SourceError, ValueError) as exc:
        raise HandsimError(str(exc)) from None
    print(summary.line())
    return a.EXIT_INTERRUPTED if summary.interrupted else 0


def score(ns: argparse.Namespace) -> int:
    from handsim.eval.clip_score import score_clip

    params = a.tracker_params(ns.params, [ns.tracker], single=True).get(ns.tracker, {})
    run = score_clip(ns.video, Path(ns.truth), ns.tracker,
                     Path(ns.masks) if ns.masks else None, params, ns.criterion)
    if ns.json:
        print(json.dumps(run))
    else:
        for key in SCORE_KEYS:
            print(f"{key:22s} {run[key]}")
    return 0


def add_parsers(sub) -> None:
    import tracker

    t = sub.add_parser("track", help="track a camera, a video or a folder of images")
    t.add_argument("--source", required=True, help="0, /dev/video0, clip.mp4 or frames_dir/")
    t.add_argument("--tracker", default=tracker.DEFAULT,
                   help=f"a tracker name or import path (default: {tracker.DEFAULT})")
    t.add_argument("--params", default=None, help='its parameters as JSON: \'{"n_nby": 15}\'')
    t.add_argument("--init", default="auto", help="x,y,w,h or auto (hold a hand in the box)")
    t.add_argument("--out", required=True, help="trajectory CSV, written as it goes")
    t.add_argument("--video", default=None, help="also write an annotated video (.mp4)")
    t.add_argument("--view", action="store_true", help="serve a live view over HTTP")
    t.add_argument("--host", default="127.0.0.1", help="view address (default: loopback)")
    t.add_argument("--port", type=a.port, default=8765, help="view port (default: 8765)")
    t.set_defaults(func=track)
    s = sub.add_parser("score", help="score a tracker on an annotated clip")
    s.add_argument("--video", required=True, help="clip.mp4 or frames_dir/")
    s.add_argument("--truth", required=True, help="truth.csv (ours) or groundtruth_rect.txt")
    s.add_argument("--masks", default=None, help="hand masks from handtrack render --masks")
    s.add_argument("--tracker", default=tracker.DEFAULT,
                   help=f"a tracker name or import path (default: {tracker.DEFAULT})")
    s.add_argument("--params", default=None, help='its parameters as JSON: \'{"n_nby": 15}\'')
    s.add_argument("--criterion", choices=("hull", "mask"), default="hull",
                   help="with --masks: inside the hand's convex hull (default) or on a hand "
                   "pixel; without masks, inside the true box")
    s.add_argument("--json", action="store_true", help="print the metrics as one JSON line")
    s.set_defaults(func=score)
