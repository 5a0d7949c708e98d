"""OpenCV's own single-object trackers behind the tracker API: the peers a user would pick.

``opencv-mil`` (Babenko et al.'s multiple-instance learning) is in every OpenCV build;
``opencv-kcf`` (Henriques et al.'s kernelised correlation filters) and ``opencv-csrt`` (Lukezic
et al.'s discriminative correlation filter with channel and spatial reliability) come with the
contrib build: ``pip uninstall opencv-python-headless && pip install
opencv-contrib-python-headless`` (same version) puts them in place. OpenCV's trackers take BGR
frames and report a box, never a loss of the target unless ``update`` says so.
"""

from __future__ import annotations

import ctypes
import ctypes.util

import cv2
import numpy as np

from tracker.api import Tracker, TrackResult

#: Adapter name -> the cv2 class names that create it, tried in order (OpenCV 4.x and 5.x
#: builds spell them differently; KCF and CSRT are in contrib only).
ADAPTERS = {
    "opencv-mil": ("TrackerMIL",),
    "opencv-kcf": ("TrackerKCF", "legacy.TrackerKCF"),
    "opencv-csrt": ("TrackerCSRT", "legacy.TrackerCSRT"),
}
RNG_SEED = 0
CONTRIB_HINT = ("install OpenCV's contrib build in place of the headless one: pip uninstall "
                "opencv-python-headless && pip install opencv-contrib-python-headless")


def _seed_c_rand(seed: int) -> None:
    """``srand(seed)`` in the C library OpenCV calls ``rand()`` from."""
    try:
        libc = ctypes.CDLL(None)  # the process's own symbols, libc among them (POSIX)
    except OSError:
        path = ctypes.util.find_library("c") or ctypes.util.find_library("msvcrt")
        if path is None:
            return
        libc = ctypes.CDLL(path)
    libc.srand(ctypes.c_uint(seed))


def _factory(name: str):
    for path in ADAPTERS[name]:
        obj = cv2
        for part in path.split("."):
            obj = getattr(obj, part, None)
        create = getattr(obj, "create", None) if obj is not None else None
        if create is not None:
            return create
    return None


def available() -> list[str]:
    """The adapters this OpenCV build provides."""
    return [n for n in ADAPTERS if _factory(n) is not None]


def make(name: str, **params) -> OpenCVTracker:
    if params:
        raise ValueError(f"{name} takes no parameters, got {sorted(params)}")
    if _factory(name) is None:
        raise ValueError(f"{name} needs OpenCV's contrib trackers, not in cv2 "
                         f"{cv2.__version__} here: {CONTRIB_HINT}")
    return OpenCVTracker(name)


class OpenCVTracker(Tracker):
    """One of OpenCV's trackers (``cv2.Tracker``), re-created at every ``init``."""

    def __init__(self, name: str) -> None:
        super().__init__()
        self.name = name
        self._tracker = None
        self._box = (0.0, 0.0, 0.0, 0.0)

    def _result(self, box, lost: bool) -> TrackResult:
        x, y, w, h = (float(v) for v in box)
        return TrackResult((x + w / 2, y + h / 2), (x, y, w, h), np.zeros((0, 2), np.float32),
                           np.zeros(0, np.int8), lost)

    def _init(self, frame: np.ndarray, box: tuple[float, float, float, float]) -> TrackResult:
        # OpenCV's trackers draw from cv::theRNG and (MIL's Haar features) C's rand(): reseed
        # both, so that a run is the same bit for bit however many ran before it here.
        cv2.setRNGSeed(RNG_SEED)
        _seed_c_rand(RNG_SEED)
        self._tracker = _factory(self.name)()
        self._box = tuple(int(round(v)) for v in box)
        self._tracker.init(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR), self._box)
        return self._result(self._box, False)

    def _update(self, frame: np.ndarray) -> TrackResult:
        ok, box = self._tracker.update(cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
        if ok:
            self._box = tuple(box)
        return self._result(self._box, not ok)
