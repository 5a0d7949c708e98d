"""A tracker that answers from its result files: how the bench and ``score`` read them.

Result files (:mod:`handsim.eval.formats.result_files`) hold what a tracker answered at each
frame of a sequence from its start. Replayed through the bench's own loop, their answers are
scored exactly as a plugin's: a box's centre is its estimate, a centre alone gets the start
box's size around it (as :func:`tracker.api.as_result` sizes a plugin's ``(x, y)``), and a line
without an answer is a lost frame. The times file, where there is one, stands for the time the
tracker took; a VOT reset run, where there is one, is the run the reset protocol scores.
"""

from __future__ import annotations

import numpy as np

from handsim.eval.formats import result_files
from tracker.api import Tracker, TrackResult, as_result


class Replay(Tracker):
    """The answers of ``files`` (:class:`~handsim.eval.formats.result_files.Files`), frame by
    frame; :meth:`load` reads them once the sequence's length from its start is known."""

    recovers = True  # a file may answer again after a line without an answer

    def __init__(self, files: result_files.Files, name: str) -> None:
        super().__init__()
        self.files, self.name = files, name
        self.answers: list | None = None
        self.times = np.zeros(0)
        self.reset: tuple[np.ndarray, np.ndarray] | None = None
        self.k = 0
        self.size = (0.0, 0.0)

    def load(self, frames: int) -> None:
        """Read the files for a sequence of ``frames`` frames from its start (one line each)."""
        f = self.files
        self.answers = result_files.read_answers(f.boxes, frames)
        self.times = result_files.read_times(f.times, frames) if f.times else np.zeros(frames)
        self.reset = result_files.read_reset(f.reset, frames) if f.reset else None

    def seconds(self) -> float:
        """[s] the time the file gives for the frame last answered (0 without a times file)."""
        return float(self.times[self.k])

    def _init(self, frame: np.ndarray, box) -> TrackResult:
        if self.answers is None:
            raise RuntimeError("Replay.load(frames) comes before init")
        self.k, self.size = 0, (box[2], box[3])
        return as_result(tuple(box), self.name)

    def _update(self, frame: np.ndarray) -> TrackResult:
        self.k += 1
        return as_result(self.answers[self.k], self.name, self.size)
