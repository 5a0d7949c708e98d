"""The guided flock's recovery (:class:`tracker.guided.Guided`): finding the hand again after a
loss, and noticing that it left the frame.

After a loss, skin blobs of the hand's size are searched near the last position, then in the
whole frame. A hand that leaves the frame is lost until a *moving* skin blob cut by the frame's
edge comes in: otherwise the flock holds still skin-coloured things at the exit (a chair) and
misses the hand that comes back beside them (docs/tuning.md).
"""

from __future__ import annotations

import numpy as np

from tracker import likelihood
from tracker.api import TrackResult, box_around


class Recovery:
    """Re-detection and the frame's edge, on the guided flock's state (its ``p``, ``out``,
    ``size``, ``span``, ``scale``, ``model``, and its ``_likelihood``, ``_found`` and
    ``_result``)."""

    def _redetect(self, frame: np.ndarray, prev: np.ndarray) -> TrackResult:
        """Skin blobs of the hand's size: near the last position first, then anywhere."""
        H, W = frame.shape[:2]
        self.frames_lost += 1
        if self.frames_lost <= self.p.near_frames:
            lo = np.clip(np.floor(self.out - 3 * self.size), 0, (W - 1, H - 1)).astype(int)
            hi = np.clip(np.ceil(self.out + 3 * self.size), lo + 1, (W, H)).astype(int)
            region, gate = (*lo, *hi), 2 * self.span
        else:
            region, gate = (0, 0, W, H), float(max(W, H))
        centre = self._search(frame, prev, region, gate, self.p.motion_floor, edge=False)
        if centre is None:
            return self._result(True)
        self._found(frame, centre)
        return self._result(False)

    def _leaving(self, frame: np.ndarray, predicted: np.ndarray) -> bool:
        """The hand is going out of the frame: its centre predicted past the edge (a fast
        exit), or its window cut by the edge holding less than ``exit_share`` of the skin it
        held at the start (a slow one: the flock follows the visible part, which slows)."""
        H, W = frame.shape[:2]
        if likelihood.leaving(predicted, (H, W)):
            return True
        x, y, w, h = box_around(predicted, *self.size)
        if x > 0 and y > 0 and x + w < W and y + h < H:
            return False
        return self._skin_share(frame, predicted) < self.p.exit_share * self.skin0

    def _skin_share(self, frame: np.ndarray, centre: np.ndarray) -> float:
        """Mean skin likelihood in [0, 1] over the hand-sized window at ``centre``, every
        ``scale``-th pixel; the part outside the frame counts as no skin."""
        H, W = frame.shape[:2]
        x, y, w, h = box_around(centre, *self.size)
        x0, y0 = int(np.clip(x, 0, W)), int(np.clip(y, 0, H))
        x1, y1 = int(np.clip(x + w, 0, W)), int(np.clip(y + h, 0, H))
        if x1 <= x0 or y1 <= y0:
            return 0.0
        skin = self.model.backproject(likelihood.every(frame[y0:y1, x0:x1], self.scale))
        return float(skin.mean()) / 255.0 * (x1 - x0) * (y1 - y0) / max(w * h, 1e-9)

    def _reenter(self, frame: np.ndarray, prev: np.ndarray) -> bool:
        """After the hand left the frame: a *moving* skin blob of its size, cut by the frame's
        edge and coming in: followed frame to frame, it got ``enter_factor`` x (w + h) / 2
        further from the edge than it was. Still skin at the exit (a chair) is not moving; a
        swaying face is not cut by the edge; an arm settling after the hand went down moves
        along or out of the edge, a few px in at most."""
        H, W = frame.shape[:2]
        centre = self._search(frame, prev, (0, 0, W, H), float(max(W, H)), 0.0, edge=True)
        if centre is None:
            self.entering = None
            return False
        depth = float(likelihood.inset(centre, (H, W))[0])
        last = self.entering
        if last is None or np.hypot(*(centre - last[0])) > self.span:
            self.entering = (centre, depth)  # a new blob to follow
            return False
        self.entering = (centre, min(depth, last[1]))
        if depth - self.entering[1] < self.p.enter_factor * self.span:
            return False
        self._found(frame, centre)
        return True

    def _search(self, frame: np.ndarray, prev: np.ndarray, region, gate: float, floor: float,
                edge: bool) -> np.ndarray | None:
        """The likeliest hand-sized blob of L (still skin weighing ``floor``) in ``region``
        (x0, y0, x1, y1), nearest the last position within about ``gate``, if likely enough;
        with ``edge``, only blobs cut by the region's border."""
        L = self._likelihood(frame, prev, region, floor)
        s = self.scale
        centres, areas, means, boxes = likelihood.blobs(L, self.p.blob_threshold)
        if edge:
            keep = likelihood.on_edge(boxes, L.shape)
            centres, areas, means = centres[keep], areas[keep], means[keep]
        if not len(centres):
            return None
        centres = centres * s + (region[0], region[1])
        area = float(np.prod(self.size)) * np.pi / 4 / s**2  # the box's inscribed ellipse
        scores = likelihood.blob_scores(centres, areas, means, self.out, area, gate)
        best = int(np.argmax(scores))
        return centres[best] if scores[best] >= self.p.found_above else None
