"""``handtrack``: the project's one command.

Subcommands: ``bench`` (every tracker on a suite, scored as the paper's Table 2, optionally gated
against a baseline, optionally over a plate), ``sweep`` (one parameter over values, the paper's
Figure 3), ``track`` (a camera, video or folder, live; ``--augment``: a simulated hand over it,
judged exactly), ``score`` (a tracker on an annotated clip), ``record-plate`` (a plate from a
camera, checked), ``render`` (a scenario to video, truth CSV and contact sheet), ``fidelity``
(the sim-to-real gap), ``anatomy`` (hand proportions from landmark files, beside the rig's),
``postures`` and ``list`` (the shipped scenarios), ``twin`` (a scenario that replays a real
clip), ``export`` (a suite as an OTB, GOT-10k or VOT dataset). User mistakes print one line
and exit with status 2, without a traceback.

One module per family: :mod:`~.runs` (bench, sweep, stress), :mod:`~.clips` (render,
fidelity, anatomy, postures, list), :mod:`~.live` (track, score, record-plate), :mod:`~.twin`
(twin), :mod:`~.datasets` (export); :mod:`~.args` holds the shared argument types.
"""

from __future__ import annotations

import argparse
import errno
import os
import signal
import sys

from handsim.cli import args, clips, datasets, live, runs, twin, validate
from handsim.cli.args import EXIT_BROKEN_PIPE, EXIT_INTERRUPTED, EXIT_USER_ERROR
from handsim.errors import HandsimError
from tracker.kernels import KernelsUnavailable


def build_parser() -> argparse.ArgumentParser:
    parser = args.Parser(
        prog="handtrack", description="Score hand trackers on simulated webcam clips (bench, "
        "sweep), track a camera or a video (track, score), render scenarios (render, list).")
    sub = parser.add_subparsers(dest="command", required=True)
    runs.add_parsers(sub)
    live.add_parsers(sub)
    clips.add_parsers(sub)
    twin.add_parsers(sub)
    validate.add_parsers(sub)
    datasets.add_parsers(sub)
    return parser


#: OSError numbers of a disk (or quota) that is full: the user's to fix, said in one line.
FULL = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


def _terminate(signum, frame) -> None:
    raise KeyboardInterrupt  # SIGTERM stops a command as Ctrl-C does: what finished is saved


def _drop_stdout() -> None:
    """Discard what stdout still holds if it cannot be written (so the exit's flush is quiet)."""
    try:
        sys.stdout.flush()
    except OSError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def main(argv: list[str] | None = None) -> int:
    parsed = build_parser().parse_args(argv)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        code = parsed.func(parsed)
        sys.stdout.flush()  # a full disk under stdout is said here, not by the exit's flush
        return code
    except (HandsimError, KernelsUnavailable) as exc:  # numba missing: what to install
        print(f"handtrack: error: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except KeyboardInterrupt:
        print("handtrack: interrupted; what finished is saved (bench, sweep and export: rerun "
              "with --resume)", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # the reader (``| head``) has gone: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except OSError as exc:
        if exc.errno not in FULL:
            raise
        _drop_stdout()
        print(f"handtrack: error: cannot write {exc.filename or 'stdout'}: "
              f"{exc.strerror.lower()}; free some space or write elsewhere", file=sys.stderr)
        return EXIT_USER_ERROR
    finally:
        signal.signal(signal.SIGTERM, previous)
