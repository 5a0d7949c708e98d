"""Argument types and options the subcommands share; usage mistakes in one line."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence

from handsim.errors import HandsimError
from handsim.world.scenario import MAX_SEED

EXIT_USER_ERROR = 2
EXIT_REGRESSION = 1  # bench --baseline found a tracker worse than its baseline
EXIT_INTERRUPTED = 130  # as a shell reports a command ended by Ctrl-C
EXIT_BROKEN_PIPE = 141  # as a shell reports a command ended by SIGPIPE (``| head``)


class Parser(argparse.ArgumentParser):
    """argparse, with a usage mistake said in one line like every other user mistake."""

    def error(self, message: str):
        self.exit(EXIT_USER_ERROR, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def progress(total: int, desc: str, unit: str = "frame"):
    from tqdm import tqdm

    return tqdm(total=total, unit=unit, desc=desc, disable=None, smoothing=0.1)


def _whole(text: str, lo: int, hi: int, what: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = lo - 1
    if not lo <= value <= hi:
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
    return value


def positive(text: str) -> int:
    return _whole(text, 1, 2**62, "a whole number >= 1")


def non_negative(text: str) -> int:
    return _whole(text, 0, 2**62, "a whole number >= 0")


def seed(text: str) -> int:
    return _whole(text, 0, MAX_SEED, f"a whole number from 0 to {MAX_SEED}")


def port(text: str) -> int:
    return _whole(text, 1, 65535, "a port number from 1 to 65535")


def positive_seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0 < value <= 3600:
        raise argparse.ArgumentTypeError(f"must be a number of seconds in (0, 3600], got "
                                         f"{text!r}")
    return value


def positive_seconds_any(text: str) -> float:
    """A positive, finite number of seconds (no upper bound)."""
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text!r}")
    return value


def opencv_output(text: str) -> str:
    """A file or folder OpenCV writes (a video, an image, a folder of frames): a name it can
    take, refused before any work (it would crash on a byte that is not UTF-8)."""
    from handsim.io.opencv_paths import opencv_name

    try:
        opencv_name("", text)
    except HandsimError as exc:
        raise argparse.ArgumentTypeError(str(exc).lstrip()) from None
    return text


def opencv_video(text: str) -> str:
    """A video file or a folder of images OpenCV reads (``--plate``): a name it can take, and
    not a FIFO, socket or device, on which it would block deaf to signals."""
    from handsim.io.opencv_paths import opencv_input

    try:
        opencv_input("", text, folder=True)
    except HandsimError as exc:
        raise argparse.ArgumentTypeError(str(exc).lstrip()) from None
    return text


def source(text: str) -> str:
    """A tracker's source (``--source``, ``--video``): a camera, a stream URL, or a video file
    or folder OpenCV can take (checked as :func:`opencv_video`)."""
    from tracker.live.sources import SourceError, check_source

    try:
        return check_source(text)
    except SourceError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def value(text: str):
    """A swept value as typed: an int, a float, or a string."""
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def tracker_list(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def tracker_params(text: str | None, trackers: Sequence[str], single: bool = False
                   ) -> dict[str, dict]:
    """``--params`` JSON: ``{"tracker": {"name": value}}``; with ``single`` (one tracker) a
    plain ``{"name": value}`` object is that tracker's parameters."""
    if not text:
        return {}
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise HandsimError(f"--params is not JSON ({exc.msg} at character {exc.pos}); give "
                           'an object such as \'{"htfoa": {"n_nby": 15}}\'') from None
    if not isinstance(data, dict):
        raise HandsimError("--params must be a JSON object such as '{\"htfoa\": {\"n_nby\": 15}}'")
    if single and not (set(data) <= set(trackers) and all(isinstance(v, dict)
                                                         for v in data.values())):
        data = {trackers[0]: data}
    for name, params in data.items():
        if name not in trackers:
            raise HandsimError(f"--params names {name!r}, which is not among the trackers run "
                               f"({', '.join(trackers)})")
        if not isinstance(params, dict):
            raise HandsimError(f"--params for {name!r} must be an object of parameter values")
    return data


def run_options(p: argparse.ArgumentParser) -> None:
    """The options bench and sweep share."""
    p.add_argument("--suite", default="quick", help="quick, table1, extra, or a folder of .toml")
    p.add_argument("--jobs", type=positive, default=None, help="processes (default: all cores)")
    p.add_argument("--out", default="results", help="output folder (default: ./results)")
    p.add_argument("--resume", action="store_true", help="keep the runs already in --out")
    p.add_argument("--force", action="store_true",
                   help="replace the results of another run in --out")
    p.add_argument("--params", default=None,
                   help='tracker parameters as JSON: \'{"htfoa": {"n_nby": 15}}\'')
    p.add_argument("--seeds", type=positive, default=1,
                   help="episodes per scenario: its seed, seed + 1, ... (default 1)")
    p.add_argument("--criterion", choices=("hull", "mask"), default="hull",
                   help="on the hand: inside the hand's convex hull (default, as judged by eye)"
                   " or on a hand pixel")
    p.add_argument("--time-limit", type=positive_seconds_any, default=None, metavar="S",
                   help="seconds a user's tracker may take per run, else its run fails "
                   "(default: 1 s a frame of the sequence, 300 s for a quick one)")
    p.add_argument("--no-vot", action="store_true",
                   help="leave out VOT's reset protocol (a second instance of each tracker, "
                   "started again after each failure): for trackers whose instances share state")
    p.add_argument("--executor", choices=("local", "ray"), default="local",
                   help="local processes (default) or a Ray cluster (pip install '.[ray]')")
    p.add_argument("--address", default=None,
                   help="with --executor ray: the cluster's HOST:PORT (default: a local Ray)")


def frame_range(text: str) -> tuple[int, int]:
    """``A:B``: plate frames A to B, 0-based, both included."""
    first, sep, last = text.partition(":")
    try:
        lo, hi = int(first), int(last)
    except ValueError:
        lo, hi = -1, -1
    if not sep or lo < 0 or hi < lo:
        raise argparse.ArgumentTypeError(f"must be FIRST:LAST, 0-based frame indices with "
                                         f"FIRST <= LAST (both included), got {text!r}")
    return lo, hi


def plate_options(p: argparse.ArgumentParser) -> None:
    """--plate and --plate-frames: the scenarios over a real clip of a person."""
    p.add_argument("--plate", type=opencv_video, default=None,
                   help="draw the hand over this real clip (a video or a folder of frames) of a "
                   "person with no hand in view")
    p.add_argument("--plate-frames", type=frame_range, default=None, metavar="A:B",
                   help="only the plate's frames A to B (0-based, both included)")


def plate_path(ns: argparse.Namespace):
    """``--plate`` as an existing path, or None; ``--plate-frames`` alone is a mistake."""
    from pathlib import Path

    if ns.plate is None:
        if ns.plate_frames is not None:
            raise HandsimError("--plate-frames needs --plate (the clip whose frames it picks)")
        return None
    path = Path(ns.plate)
    if not path.exists():
        raise HandsimError(f"--plate {ns.plate} does not exist: give a video or a folder of "
                           "frames of a person with no hand in view (handtrack record-plate)")
    return path


def over_plate(scenario, ns: argparse.Namespace):
    """``scenario`` over ``--plate`` (if given), the plate's frames ``--plate-frames``."""
    from dataclasses import replace

    path = plate_path(ns)
    if path is None:
        return scenario
    scene = replace(scenario.scene, plate=str(path.resolve()), plate_frames=ns.plate_frames)
    return replace(scenario, scene=scene)


def suite_over_plate(ns: argparse.Namespace):
    """The suite to run and its name: ``--suite`` as given, or its scenarios over ``--plate``
    (named ``SUITE over PLATE``, so that its results are another run's)."""
    if plate_path(ns) is None:
        return ns.suite, ns.suite
    from pathlib import Path

    from handsim.eval.bench.runner import load_suite

    scenarios = [over_plate(s, ns) for s in load_suite(ns.suite)[1]]
    frames = "" if ns.plate_frames is None else "[{}:{}]".format(*ns.plate_frames)
    return scenarios, f"{ns.suite} over {Path(ns.plate).name}{frames}"
