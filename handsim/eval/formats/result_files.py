"""Trackers' result files as the tracking toolkits write them, read and written.

One text file per sequence, one line per frame of the sequence from its start frame (line 1 is
the start, the true box: OTB's and GOT-10k's toolkits write it so). A line is a box
``x,y,w,h`` [px] or a centre ``x,y``, separated by commas, tabs or spaces; ``nan`` (in any
field), a box ``0,0,0,0`` or an empty line says the tracker had no answer (lost). Where they
lie (:func:`find`), for sequence ``SEQ`` in a tracker's folder:

- the boxes: ``SEQ.txt`` (OTB) or ``SEQ/SEQ_001.txt`` (GOT-10k);
- per-frame times [s], optional: ``SEQ_time.txt``, ``times/SEQ_time.txt`` or ``SEQ/SEQ_time.txt``;
- a VOT reset run, optional: ``baseline/SEQ/SEQ_001.txt``, each line a box or a code (``1``
  initialised, ``2`` failed, ``0`` skipped; VOT's protocol, :mod:`handsim.eval.scoring.resets`).

Written numbers are Python's shortest round-trip form, so that a file read back scores exactly
as the run that wrote it. A line that does not parse, or a file of the wrong length, is a
:class:`~handsim.errors.HandsimError` naming the file and the line.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handsim.errors import HandsimError

#: VOT's codes for a result file's line: initialised, failed, skipped after a failure; a line
#: with a box (TRACKED) is a tracked frame.
INIT, FAILURE, SKIPPED, TRACKED = 1, 2, 0, -1
_SEP = re.compile(r"[,\s]+")
SHOWN = 60  # [characters] of a bad line quoted in its error
#: The line written for a frame without an answer: a box without area, which OTB's and
#: GOT-10k's toolkits score as overlapping nothing (they take NaN for a number and average it).
LOST_LINE = "0,0,0,0"


@dataclass(frozen=True)
class Files:
    """One sequence's result files: boxes, and the optional times and reset run."""

    boxes: Path
    times: Path | None
    reset: Path | None


def box_lines(boxes: np.ndarray) -> str:
    """(M, 4) boxes, NaN rows for "no answer", as the text of a result file."""
    return "".join(LOST_LINE + "\n" if not np.isfinite(b).all()
                   else ",".join(repr(float(v)) for v in b) + "\n" for b in boxes)


def time_lines(seconds: np.ndarray) -> str:
    return "".join(f"{float(s)!r}\n" for s in seconds)


def reset_lines(codes: np.ndarray, boxes: np.ndarray) -> str:
    """A reset run (codes and boxes from its start frame) as VOT's result file."""
    return "".join(",".join(repr(float(v)) for v in b) + "\n" if c == TRACKED
                   else f"{int(c)}\n" for c, b in zip(codes, boxes, strict=True))


def _numbers(path: Path, k: int, line: str) -> list[float] | None:
    text = line.strip()
    if not text:
        return None
    try:
        return [float(v) for v in _SEP.split(text.strip(","))]
    except ValueError:
        raise HandsimError(f"{path} line {k}: {text[:SHOWN]!r} is not numbers; a line is "
                           "x,y,w,h, x,y, nan or empty") from None


def _lines(path: Path, expect: int, what: str) -> list[str]:
    try:
        text = path.read_bytes().decode("utf-8-sig")  # a byte-order mark (Notepad) is dropped
    except UnicodeDecodeError:
        raise HandsimError(f"{path} is not a text file of {what}") from None
    except OSError as exc:
        raise HandsimError(f"cannot read {path}: {exc.strerror or exc}") from None
    lines = text.splitlines()
    while len(lines) > expect and not lines[-1].strip():
        lines.pop()  # trailing empty lines are the end of the file, not lost frames
    if len(lines) != expect:
        raise HandsimError(f"{path} has {_count(len(lines), 'line')}, its sequence "
                           f"{_count(expect, 'frame')} from its start (line 1 is the start "
                           "frame; handtrack export writes them)")
    return lines


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'' if n == 1 else 's'}"


def read_answers(path: Path, expect: int) -> list[tuple[float, ...] | None]:
    """Each line of a boxes file as a box (4 numbers) or a centre (2), None for no answer."""
    out: list[tuple[float, ...] | None] = []
    for k, line in enumerate(_lines(path, expect, "boxes"), 1):
        v = _numbers(path, k, line)
        if v is not None and len(v) == 1 and not math.isnan(v[0]):
            raise HandsimError(f"{path} line {k}: one number {v[0]:g}; a line is x,y,w,h, x,y, "
                               "nan or empty")
        if v is not None and len(v) not in (1, 2, 4):
            raise HandsimError(f"{path} line {k}: {len(v)} numbers; a line is x,y,w,h (a box), "
                               "x,y (a centre), nan or empty (no answer)")
        lost = v is None or len(v) == 1 or not all(map(math.isfinite, v)) or not any(v)
        if not lost and len(v) == 4 and min(v[2], v[3]) < 0:
            raise HandsimError(f"{path} line {k}: width and height must not be negative, got "
                               f"{v[2]:g} x {v[3]:g}")
        out.append(None if lost else tuple(v))
    return out


def read_times(path: Path, expect: int) -> np.ndarray:
    """Per-frame seconds (one number a line; NaN or empty: 0)."""
    out = np.zeros(expect)
    for k, line in enumerate(_lines(path, expect, "times"), 1):
        v = _numbers(path, k, line)
        if v is not None and len(v) != 1:
            raise HandsimError(f"{path} line {k}: a time file has one number [s] a line")
        out[k - 1] = v[0] if v is not None and math.isfinite(v[0]) and v[0] > 0 else 0.0
    return out


def read_reset(path: Path, expect: int) -> tuple[np.ndarray, np.ndarray]:
    """A VOT reset run: (M,) codes (``TRACKED`` for a box line) and (M, 4) boxes."""
    codes = np.full(expect, TRACKED, np.int8)
    boxes = np.full((expect, 4), np.nan)
    for k, line in enumerate(_lines(path, expect, "a VOT run"), 1):
        v = _numbers(path, k, line)
        if v is not None and len(v) == 1 and v[0] in (INIT, FAILURE, SKIPPED):
            codes[k - 1] = int(v[0])
        elif v is not None and len(v) == 4:
            boxes[k - 1] = v
        elif v is not None and len(v) >= 6 and len(v) % 2 == 0:  # a polygon: its bounds
            xy = np.reshape(v, (-1, 2))
            boxes[k - 1] = (*xy.min(axis=0), *(xy.max(axis=0) - xy.min(axis=0)))
        else:
            raise HandsimError(f"{path} line {k}: {line.strip()[:SHOWN]!r}; a VOT line is a box "
                               "x,y,w,h, a polygon x1,y1,x2,y2,..., or a code 1 (initialised), 2 "
                               "(failed), 0 (skipped)")
    if codes[0] != INIT:
        raise HandsimError(f"{path} line 1: a VOT run starts with 1 (initialised)")
    return codes, boxes


def find(folder: Path, sequence: str) -> Files:
    """The result files of ``sequence`` in a tracker's ``folder`` (see the module's layouts)."""
    boxes = _first(folder / f"{sequence}.txt", folder / sequence / f"{sequence}_001.txt")
    if boxes is None:
        raise HandsimError(f"{folder} has no result file for sequence {sequence} "
                           f"({sequence}.txt or {sequence}/{sequence}_001.txt)")
    times = _first(folder / f"{sequence}_time.txt", folder / "times" / f"{sequence}_time.txt",
                   folder / sequence / f"{sequence}_time.txt")
    return Files(boxes, times, _first(folder / "baseline" / sequence / f"{sequence}_001.txt"))


def _first(*paths: Path) -> Path | None:
    return next((p for p in paths if p.is_file()), None)


def paths(folder: Path, sequence: str) -> Files:
    """Where :func:`write` puts a sequence's files in a tracker's ``folder``."""
    return Files(folder / f"{sequence}.txt", folder / f"{sequence}_time.txt",
                 folder / "baseline" / sequence / f"{sequence}_001.txt")

