"""tracker: the guided flock (this project's tracker, ``tracker.DEFAULT``), and HTFOA, Flocks
of Features, MSEPF and CamShift as published, behind one API, with OpenCV's own trackers and any
user's tracker (a plugin or an import path) beside them.

    import tracker
    t = tracker.make(tracker.DEFAULT)            # or "htfoa", n_nby=20; "mypkg.mymod:MyTracker"
    t.init(frame, (x, y, w, h))
    result = t.update(next_frame)   # TrackResult: centroid, box, points, groups, lost
"""

from __future__ import annotations

from tracker.api import ProtocolError, Tracker, TrackerProtocol, TrackResult
from tracker.camshift import CamShift, CamShiftParams
from tracker.fof import FoF, FoFParams
from tracker.guided import Guided
from tracker.guided_params import GuidedParams
from tracker.htfoa import HTFOA, HTFOAParams
from tracker.msepf import MSEPF, MSEPFParams
from tracker.registry import BENCH, DEFAULT, PUBLISHED, is_import_path, make, names

__all__ = ["make", "names", "is_import_path", "DEFAULT", "PUBLISHED", "BENCH", "Guided",
           "GuidedParams", "Tracker", "TrackerProtocol", "TrackResult", "ProtocolError", "HTFOA",
           "FoF", "MSEPF", "CamShift", "HTFOAParams", "FoFParams", "MSEPFParams",
           "CamShiftParams"]
