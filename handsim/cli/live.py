"""``handtrack track``, ``score`` and ``record-plate``: a camera, a stream, a video or a folder."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path

from handsim.cli import args as a
from handsim.errors import HandsimError
from handsim.eval.formats import outputs, strict_json

SOURCE_HELP = ("0, /dev/video0, http://camera/video.mjpg (MJPEG), rtsp://camera/stream, clip.mp4 "
               "or frames_dir/")
SCORE_KEYS = ("sequence", "tracker", "criterion", "frames", "start", "tracked_frames",
              "judged_frames", "on_hand_fraction", "precision_20px", "mean_center_error_px",
              "success_auc", "mean_iou", "vot_failures", "vot_failure_rate", "vot_accuracy",
              "ms_per_frame", "lost_at", "lost_cause")


def _say(line: str) -> None:
    print(line, flush=True)


def _source_path(spec: str) -> Path | None:
    """The source as a path to keep outputs off, or None (a URL, a camera, nothing there)."""
    from tracker.live.stream import is_url

    return None if is_url(spec) or not Path(spec).exists() else Path(spec)


def reconnect_attempts(text: str) -> int:
    """``--reconnect``: a whole number of attempts, 0 or more."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"must be a whole number >= 0 (attempts), got {text!r}")
    return int(text)


def track(ns: argparse.Namespace) -> int:
    from tracker.live.loop import parse_init, track
    from tracker.live.sources import SourceError
    from tracker.live.stream import Reconnect

    outs = {"--out": outputs.output_file("--out", ns.out),
            "--video": ns.video and outputs.output_file("--video", ns.video, (".mp4",))}
    augment = Path(ns.augment) if ns.augment else None
    outputs.check_distinct({"--source": _source_path(ns.source),
                            "--augment": augment if augment and augment.is_file() else None},
                           outs)
    params = a.tracker_params(ns.params, [ns.tracker], single=True).get(ns.tracker, {})
    try:
        init = parse_init(ns.init)
        if ns.augment and ns.init != "auto":
            raise HandsimError("--augment starts the tracker on the simulated hand's true box;"
                               " leave out --init")
        reconnect = Reconnect(attempts=ns.reconnect)
        view = _view(ns)
        try:
            if ns.augment:
                return _augmented(ns, outs, params, view, reconnect)
            summary = track(ns.source, outs["--out"], ns.tracker, init, outs["--video"],
                            view, params=params, announce=_say, reconnect=reconnect)
        finally:
            if view is not None:
                view.close()
    except (SourceError, ValueError) as exc:
        raise HandsimError(str(exc)) from None
    print(summary.line())
    return a.EXIT_INTERRUPTED if summary.interrupted else 0


def _view(ns: argparse.Namespace):
    if not ns.view:
        return None
    from tracker.live.view import ViewServer

    try:
        view = ViewServer(ns.host, ns.port)
    except OSError as exc:
        raise HandsimError(f"cannot serve the view on {ns.host}:{ns.port}: {exc.strerror}; "
                           "try --port") from None
    print(f"live view: {view.url}", flush=True)
    return view


def _augmented(ns: argparse.Namespace, outs: dict, params: dict, view, reconnect) -> int:
    """``track --augment``: the scenario's hand over the source, scored against exact truth."""
    import cv2

    from handsim.eval.formats.clip_writer import open_video
    from handsim.eval.live.augment import augment
    from handsim.world.scenario import load_scenario
    from tracker.live.sources import open_source

    def say(line: str) -> None:
        _say(line)
        if view is not None:
            view.update(note=line)

    scenario = load_scenario(ns.augment)
    src = open_source(ns.source, reconnect, say)
    writer = partial = None
    try:
        print(src.describe(), flush=True)
        publish = []
        if view is not None:
            view.update(tracker=ns.tracker, source=f"{scenario.name} over {src.describe()}")
            publish.append(lambda img, status: view.publish(img, **status))
        if outs["--video"] is not None:
            partial = outs["--video"].with_name(f".{outs['--video'].stem}.partial.mp4")
            writer = open_video(partial, src.fps, (640, 480))
            publish.append(lambda img, status: writer.write(cv2.cvtColor(img,
                                                                         cv2.COLOR_RGB2BGR)))
        run = augment(src.frames(), src.fps, src.describe(), scenario, outs["--out"],
                      ns.tracker, params, ns.seed,
                      (lambda img, status: [f(img, status) for f in publish]) if publish
                      else None, realtime=view is not None and not src.live)
        if writer is not None:
            writer.release()
            writer = None
            partial.replace(outs["--video"])
    finally:
        src.close()
        if writer is not None:
            writer.release()
        if partial is not None:
            partial.unlink(missing_ok=True)
    lost = "never lost" if run["lost_at"] is None else f"lost at frame {run['lost_at']} " \
        f"({run['lost_cause']})"
    end = " (interrupted)" if run["interrupted"] else \
        ("" if src.ended == "source ended" else f" ({src.ended})")
    print(f"{scenario.name} over {src.name}: {run['frames']} frames{end}; {ns.tracker} tracked "
          f"{run['tracked_frames']} frames from frame {run['start']}, {lost}; on the hand in "
          f"{run['on_hand_fraction']:.1%} of judged frames, precision at 20 px "
          f"{run['precision_20px']:.2f}; wrote {outs['--out']}"
          + (f", {outs['--video']}" if outs["--video"] else ""))
    return a.EXIT_INTERRUPTED if run["interrupted"] else 0


@contextlib.contextmanager
def tracker_output_to_stderr() -> Iterator[None]:
    """What a tracker prints in the block, from Python or from C, goes to stderr: the
    command's stdout holds its result alone (``score --json``: one JSON line)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def _check_masks(ns: argparse.Namespace) -> None:
    """``--masks`` of this clip (its frames, its hand), and ``--criterion`` only with them."""
    from handsim.eval.formats.masks import check_masks_match, load_masks
    from handsim.eval.formats.truth_csv import read_truth

    if ns.masks is None:
        if ns.criterion is not None:
            raise HandsimError(f"--criterion {ns.criterion} needs --masks (handtrack render "
                               "--masks); without masks a frame is judged by its true box")
        return
    from tracker.live.sources import SourceError, open_source

    masks, truth = load_masks(Path(ns.masks)), read_truth(Path(ns.truth))
    try:
        src = open_source(ns.video)
    except SourceError as exc:
        raise HandsimError(str(exc)) from None
    src.close()
    if masks.shape[1:] != src.size[::-1]:
        raise HandsimError(f"--masks {ns.masks} holds {masks.shape[2]}x{masks.shape[1]} masks, "
                           f"the frames of --video {ns.video} are {src.size[0]}x{src.size[1]}: "
                           "give the masks rendered with this clip")
    check_masks_match(masks, truth.box, f"--masks {ns.masks}", f"--truth {ns.truth}")


def score(ns: argparse.Namespace) -> int:
    from handsim.eval.scoring.clip_score import score_clip
    from handsim.eval.scoring.score import CROSSING_KEYS

    params = a.tracker_params(ns.params, [ns.tracker], single=True).get(ns.tracker, {})
    _check_masks(ns)
    with tracker_output_to_stderr():
        run = score_clip(ns.video, Path(ns.truth), ns.tracker,
                         Path(ns.masks) if ns.masks else None, params, ns.criterion or "hull",
                         _results_file(ns))
    if ns.json:
        print(strict_json.dumps(run))
    else:
        for key in SCORE_KEYS + CROSSING_KEYS:
            if key in run:  # crossings: only where both hands' landmarks are beside the truth
                v = run[key]
                print(f"{key:22s} {round(v, 6) if isinstance(v, float) else v}")
    return 0


def _results_file(ns: argparse.Namespace) -> Path | None:
    """``--results``: a result file to score instead of running a tracker, checked."""
    import tracker

    if ns.results is None:
        return None
    path = Path(ns.results)
    if not path.is_file():
        raise HandsimError(f"--results {path} is not a file; give one tracker's result file for "
                           "this clip (one box x,y,w,h a line from the start frame)")
    if ns.tracker != tracker.DEFAULT or ns.params:
        raise HandsimError("--results scores a file instead of a tracker: leave out --tracker "
                           "and --params")
    return path


def record_plate(ns: argparse.Namespace) -> int:
    import sys

    from handsim.eval.live import recording
    from tracker.live.sources import SourceError, open_source

    out = outputs.empty_folder("--out", ns.out)
    outputs.check_distinct({"--source": _source_path(ns.source)}, {"--out": out})
    if out.is_dir():
        out.rmdir()  # empty: the finished recording is renamed onto its name
    try:  # a stream that drops is reconnected, as by track; the recording goes on
        src = open_source(ns.source, announce=_say)
    except SourceError as exc:
        raise HandsimError(str(exc)) from None
    try:
        print(src.describe(), flush=True)
        count = max(int(round(ns.seconds * src.fps)), 1)
        with a.progress(count, "record-plate") as bar:
            n = recording.record(src.frames(), count, out, bar.update)
    finally:
        src.close()
    found = recording.check(recording.read_back(out))
    for line in found.warnings():
        print(f"handtrack: warning: {line}", file=sys.stderr)
    verdict = "checked: one face, no moving hand" if not found.warnings() else \
        "check the warnings above"
    print(f"wrote {n} frames ({n / src.fps:.1f} s) to {out}; {verdict}; use it as --plate {out}"
          f" or [scene] plate = \"{out}\"")
    return 0


def add_parsers(sub) -> None:
    import tracker

    t = sub.add_parser("track", help="track a camera, a network stream, a video or images")
    t.add_argument("--source", type=a.source, required=True, help=SOURCE_HELP)
    t.add_argument("--tracker", default=tracker.DEFAULT,
                   help=f"a tracker name or import path (default: {tracker.DEFAULT})")
    t.add_argument("--params", default=None, help='its parameters as JSON: \'{"n_nby": 15}\'')
    t.add_argument("--init", default="auto", help="x,y,w,h or auto (hold a hand in the box)")
    t.add_argument("--out", required=True, help="trajectory CSV, written as it goes")
    t.add_argument("--video", type=a.opencv_output, default=None,
                   help="also write an annotated video (.mp4)")
    t.add_argument("--augment", default=None, metavar="SCENARIO",
                   help="draw this scenario's simulated hand over the source (its first second "
                   "is the plate) and score the tracker on it against exact truth")
    t.add_argument("--seed", type=a.seed, default=None,
                   help="with --augment: the episode seed (default: the scenario's)")
    t.add_argument("--reconnect", type=reconnect_attempts, default=6, metavar="N",
                   help="a stream URL that drops is reopened up to N times, waiting 0.5 s, "
                   "then twice as long each time, at most 8 s (default: 6; 0: end at a drop)")
    t.add_argument("--view", action="store_true",
                   help="serve a live view over HTTP: the stream and the run's status")
    t.add_argument("--host", default="127.0.0.1", help="view address (default: loopback)")
    t.add_argument("--port", type=a.port, default=8765, help="view port (default: 8765)")
    t.set_defaults(func=track)
    r = sub.add_parser("record-plate", help="record a plate: you at your desk, no hand in view")
    r.add_argument("--source", type=a.source, required=True, help=SOURCE_HELP)
    r.add_argument("--seconds", type=a.positive_seconds, default=10.0,
                   help="how long to record (default: 10)")
    r.add_argument("--out", type=a.opencv_output, required=True,
                   help="a new folder for the frames (PNG)")
    r.set_defaults(func=record_plate)
    s = sub.add_parser("score", help="score a tracker on an annotated clip")
    s.add_argument("--video", type=a.source, required=True, help="clip.mp4 or frames_dir/")
    s.add_argument("--truth", required=True, help="truth.csv (ours) or groundtruth_rect.txt")
    s.add_argument("--masks", default=None, help="hand masks from handtrack render --masks")
    s.add_argument("--tracker", default=tracker.DEFAULT,
                   help=f"a tracker name or import path (default: {tracker.DEFAULT})")
    s.add_argument("--params", default=None, help='its parameters as JSON: \'{"n_nby": 15}\'')
    s.add_argument("--criterion", choices=("hull", "mask"), default=None,
                   help="with --masks: inside the hand's convex hull (default) or on a hand "
                   "pixel; without masks a frame is judged by its true box")
    s.add_argument("--results", default=None, metavar="FILE",
                   help="score this result file (one box x,y,w,h or centre x,y a line from the "
                   "start frame; nan or empty: lost) instead of running a tracker")
    s.add_argument("--json", action="store_true", help="print the metrics as one JSON line")
    s.set_defaults(func=score)
