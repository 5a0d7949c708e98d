"""tracker: HTFOA, Flocks of Features, MSEPF and CamShift behind one API.

    import tracker
    t = tracker.make("htfoa", n_nby=20)
    t.init(frame, (x, y, w, h))
    result = t.update(next_frame)   # TrackResult: centroid, box, points, groups, lost
"""

from __future__ import annotations

from tracker.api import Tracker, TrackResult
from tracker.camshift import CamShift, CamShiftParams
from tracker.fof import FoF, FoFParams
from tracker.htfoa import HTFOA, HTFOAParams
from tracker.msepf import MSEPF, MSEPFParams
from tracker.params import build

_REGISTRY = {
    "htfoa": (HTFOA, HTFOAParams),
    "fof": (FoF, FoFParams),
    "msepf": (MSEPF, MSEPFParams),
    "camshift": (CamShift, CamShiftParams),
}


def names() -> list[str]:
    """The trackers :func:`make` knows, in the paper's order of interest."""
    return list(_REGISTRY)


def make(name: str, **params) -> Tracker:
    """A tracker by name, its parameters checked (``ValueError`` names what is wrong)."""
    if name not in _REGISTRY:
        raise ValueError(f"unknown tracker {name!r}; choose one of {', '.join(_REGISTRY)}")
    cls, params_cls = _REGISTRY[name]
    return cls(build(params_cls, params))


__all__ = ["make", "names", "Tracker", "TrackResult", "HTFOA", "FoF", "MSEPF", "CamShift",
           "HTFOAParams", "FoFParams", "MSEPFParams", "CamShiftParams"]
