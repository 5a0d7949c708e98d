"""tracker: HTFOA, Flocks of Features, MSEPF and CamShift behind one API, with OpenCV's own
trackers and any user's tracker (a plugin or an import path) beside them.

    import tracker
    t = tracker.make("htfoa", n_nby=20)          # or "mypkg.mymod:MyTracker"
    t.init(frame, (x, y, w, h))
    result = t.update(next_frame)   # TrackResult: centroid, box, points, groups, lost
"""

from __future__ import annotations

from tracker.api import ProtocolError, Tracker, TrackerProtocol, TrackResult
from tracker.camshift import CamShift, CamShiftParams
from tracker.fof import FoF, FoFParams
from tracker.htfoa import HTFOA, HTFOAParams
from tracker.msepf import MSEPF, MSEPFParams
from tracker.registry import PUBLISHED, is_import_path, make, names

__all__ = ["make", "names", "is_import_path", "PUBLISHED", "Tracker", "TrackerProtocol",
           "TrackResult", "ProtocolError", "HTFOA", "FoF", "MSEPF", "CamShift", "HTFOAParams",
           "FoFParams", "MSEPFParams", "CamShiftParams"]
