"""What one tracker answered on one sequence, frame by frame, as the bench's loop records it.

The bench scores a run from its trace (:func:`handsim.eval.scoring.score.score_run`) and
writes it as the tracker's result files (:mod:`handsim.eval.formats.result_files`): the boxes
it is judged by, its time per frame and its run under VOT's reset protocol.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from handsim.eval.formats import result_files
from handsim.eval.scoring import overlap, resets
from handsim.render.ground_truth import CRITERIA


class Trace:
    """A tracker's answers on an ``n``-frame sequence (NaN before its start)."""

    def __init__(self, n: int) -> None:
        self.c = np.full((n, 2), np.nan)  # centroid [px]
        self.box = np.full((n, 4), np.nan)  # reported box x, y, w, h [px]
        self.lost = np.zeros(n, bool)
        self.on = {c: np.zeros(n, bool) for c in CRITERIA}  # centroid on the hand, by criterion
        self.times = np.zeros(n)  # [s] each update
        self.seconds = 0.0  # [s] all updates, summed in frame order
        self.reset: resets.ResetRun | None = None
        self.start: int | None = None
        #: (codes, boxes) of the reset protocol as scored, once the run is over (None: none).
        self.reset_codes: tuple[np.ndarray, np.ndarray] | None = None

    def begin(self, k: int, centroid: np.ndarray, truth_box: np.ndarray) -> None:
        """The start at frame ``k``: the truth's centroid and box, on the hand."""
        self.c[k], self.box[k] = centroid, truth_box
        for c in CRITERIA:
            self.on[c][k] = True

    def protocol(self, n: int, k: int, frame_size: tuple[int, int], make, **checks) -> None:
        """Run VOT's reset protocol beside this run from its start frame ``k``
        (:class:`~handsim.eval.scoring.resets.ResetRun`: ``make``, ``check``, ``fails``)."""
        self.reset = resets.ResetRun(n, make, frame_size, **checks)
        self.reset.start(k)

    def answer(self, k: int, result, seconds: float) -> None:
        """The tracker's :class:`tracker.TrackResult` at frame ``k``, which took ``seconds``."""
        self.c[k], self.box[k], self.lost[k] = result.centroid, result.box, result.lost
        self.times[k] = seconds
        self.seconds += seconds

    def scored(self, k: int) -> np.ndarray:
        """(4,) the box frame ``k`` is judged by (:func:`overlap.scored_box`), NaN if none."""
        return overlap.scored_box(self.c[k], self.box[k], self.lost[k])

    def scored_all(self) -> np.ndarray:
        """(N, 4) :meth:`scored` of every frame."""
        answered = ~self.lost & np.isfinite(self.c).all(axis=1)
        return overlap.scored_boxes(self.c, self.box, answered)

    def files(self, sequence: str) -> dict[str, str]:
        """The run's result files (path inside the tracker's folder: text,
        :mod:`~handsim.eval.formats.result_files`): the boxes it was judged by (line 1 the
        start box), its time per frame, and its VOT reset run where it had one."""
        s = self.start
        boxes = self.scored_all()[s:]
        boxes[0] = self.box[s]
        where = result_files.paths(Path(), sequence)
        out = {str(where.boxes): result_files.box_lines(boxes),
               str(where.times): result_files.time_lines(self.times[s:])}
        if self.reset_codes is not None:
            codes, got = self.reset_codes
            out[str(where.reset)] = result_files.reset_lines(codes[s:], got[s:])
        return out
